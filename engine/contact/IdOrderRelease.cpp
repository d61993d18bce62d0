#include "engine/contact/IdOrderRelease.hpp"

#include <algorithm>

namespace fracviz {

namespace {
bool byId(const CollisionRecord& a, const CollisionRecord& b) { return a.id < b.id; }
}  // namespace

void releaseInIdOrder(CollisionLog& held, int lowestOpen, CollisionSink& sink) {
  if (held.empty()) return;
  if (!std::is_sorted(held.begin(), held.end(), byId)) std::sort(held.begin(), held.end(), byId);
  auto last = held.begin();
  while (last != held.end() && last->id < lowestOpen) sink.ended(*last++);
  held.erase(held.begin(), last);
}

void holdInIdOrder(CollisionLog& held, const CollisionRecord& record, int lowestOpen, CollisionSink& sink) {
  if (held.empty() && record.id < lowestOpen) {  // the common case: nothing older is still going
    sink.ended(record);
    return;
  }
  held.insert(std::upper_bound(held.begin(), held.end(), record, byId), record);
  releaseInIdOrder(held, lowestOpen, sink);
}

}  // namespace fracviz
