#include "engine/contact/CollisionRecord.hpp"

namespace fracviz {

std::string_view toString(EndCriterion c) {
  switch (c) {
    case EndCriterion::OverlapClosed: return "overlap-closed(eq24)";
    case EndCriterion::ForceVanished: return "force-vanished(eq25)";
    case EndCriterion::ForceDecayed: return "force-decayed(eq26)";
    case EndCriterion::Unfinished: return "unfinished";
  }
  return "?";
}

std::string_view toString(Outcome o) {
  switch (o) {
    case Outcome::Rebound: return "rebound";
    case Outcome::Torsion: return "torsion";
    case Outcome::Sliding: return "sliding";
    case Outcome::Rolling: return "rolling";
    case Outcome::Stick: return "stick";
    case Outcome::Adhesion: return "adhesion";
    case Outcome::Unfinished: return "unfinished";
  }
  return "?";
}

}  // namespace fracviz
