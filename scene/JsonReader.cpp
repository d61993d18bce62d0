#include "scene/JsonReader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fracviz {

namespace {
constexpr std::size_t maxDescribed = 60;

// Shortens `text` to at most `size` bytes + "...", not inside a UTF-8 sequence.
std::string shortened(std::string text, std::size_t size) {
  if (text.size() <= size + 3) return text;
  std::size_t cut = size;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // a continuation byte
  return text.substr(0, cut) + "...";
}

bool plainKey(std::string_view key) {
  return !key.empty() && key.size() <= maxDescribed && std::all_of(key.begin(), key.end(), [](char ch) {
    return ch > ' ' && ch < 0x7f && ch != '.' && ch != '[' && ch != ']' && ch != '"';
  });
}

// Length of the UTF-8 sequence starting at text[i], 0 if it is not one.
std::size_t utf8Length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  std::size_t n = lead < 0x80 ? 1 : lead >= 0xC2 && lead <= 0xDF ? 2 : lead >= 0xE0 && lead <= 0xEF ? 3
                                   : lead >= 0xF0 && lead <= 0xF4 ? 4 : 0;
  if (n == 0 || i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
  if (n == 3 && ((lead == 0xE0 && byte(i + 1) < 0xA0) || (lead == 0xED && byte(i + 1) >= 0xA0))) return 0;
  if (n == 4 && ((lead == 0xF0 && byte(i + 1) < 0x90) || (lead == 0xF4 && byte(i + 1) >= 0x90))) return 0;
  return n;
}
}  // namespace

std::string memberPath(const std::string& path, std::string_view key) {
  if (plainKey(key)) return path.empty() ? std::string(key) : path + "." + std::string(key);
  const std::string quoted = printable(  // dump() keeps DEL
      nlohmann::json(std::string(key)).dump(-1, ' ', /*ensure_ascii=*/true, nlohmann::json::error_handler_t::replace));
  return path + "[" + (quoted.size() > maxDescribed ? quoted.substr(0, maxDescribed - 4) + "...\"" : quoted) + "]";
}

std::string printable(std::string_view text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto ch = static_cast<unsigned char>(text[i]);
    const std::size_t n = utf8Length(text, i);
    if (n == 0) {
      out += "\\x";
      out += hex[ch >> 4];
      out += hex[ch & 15];
      ++i;
    } else if (ch < 0x20 || ch == 0x7f) {
      out += "\\u00";
      out += hex[ch >> 4];
      out += hex[ch & 15];
      ++i;
    } else {
      out.append(text.substr(i, n));
      i += n;
    }
  }
  return out;
}

std::string describe(const nlohmann::json& value) {
  std::string text;
  if (value.is_number_float())
    text = formatNumber(value.get<double>());  // dump() would write a non-finite number as null
  else
    text = printable(value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));  // dump() keeps DEL
  return shortened(std::move(text), maxDescribed - 3);
}

JsonReader::JsonReader(const nlohmann::json& value, std::string path) : value_(&value), path_(std::move(path)) {}

std::string JsonReader::pathOf(std::string_view key) const { return memberPath(path_, key); }

std::size_t JsonReader::oneOf(std::initializer_list<std::string_view> names) const {
  std::size_t index = 0;
  std::string list;
  for (std::string_view name : names) {
    if (value_->is_string() && value_->get_ref<const std::string&>() == name) return index;
    list += (index++ == 0 ? "" : ", ") + std::string(name);
  }
  fail("must be one of " + list);
}

void JsonReader::fail(std::string_view expected) const {
  throw SceneError((path_.empty() ? std::string("(document)") : path_) + ": " + std::string(expected) + ", got " +
                   describe(*value_));
}

void JsonReader::failWith(std::string_view message) const {
  throw SceneError((path_.empty() ? std::string("(document)") : path_) + ": " + std::string(message));
}

void JsonReader::expectObject() const {
  if (!value_->is_object()) fail("expected an object");
}

bool JsonReader::has(std::string_view key) const {
  expectObject();
  return value_->contains(key);
}

std::optional<JsonReader> JsonReader::optional(std::string_view key) {
  expectObject();
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
  const auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return JsonReader(*it, pathOf(key));
}

JsonReader JsonReader::required(std::string_view key) {
  std::optional<JsonReader> member = optional(key);
  if (!member) throw SceneError(pathOf(key) + ": required key is missing");
  return *member;
}

void JsonReader::finish() const {
  expectObject();
  for (const auto& [key, unused] : value_->items()) {
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    std::string expected;
    for (const std::string& k : known_) expected += (expected.empty() ? "" : ", ") + k;
    throw SceneError(pathOf(key) + ": unknown key (expected one of: " + expected + ")");
  }
}

std::vector<JsonReader> JsonReader::elements() const {
  std::vector<JsonReader> out;
  out.reserve(size());
  for (std::size_t i = 0; i < value_->size(); ++i) out.push_back(element(i));
  return out;
}

std::size_t JsonReader::size() const {
  if (!value_->is_array()) fail("expected an array");
  return value_->size();
}

JsonReader JsonReader::element(std::size_t i) const {
  if (i >= size()) throw std::out_of_range("JsonReader::element: " + path_ + " has no element " + std::to_string(i));
  return JsonReader((*value_)[i], path_ + "[" + std::to_string(i) + "]");
}

double JsonReader::number() const {
  if (!value_->is_number()) fail("expected a number");
  const double x = value_->get<double>();
  if (!std::isfinite(x)) fail("expected a finite number");
  return x;
}

int JsonReader::integer() const {
  if (!value_->is_number()) fail("expected an integer");
  const double x = value_->get<double>();
  if (!std::isfinite(x) || x != std::floor(x) || x < std::numeric_limits<int>::min() ||
      x > std::numeric_limits<int>::max())
    fail("expected an integer");
  return static_cast<int>(x);
}

bool JsonReader::boolean() const {
  if (!value_->is_boolean()) fail("expected true or false");
  return value_->get<bool>();
}

std::string JsonReader::string() const {
  if (!value_->is_string()) fail("expected a string");
  return value_->get<std::string>();
}

Vec3 JsonReader::vector3() const {
  const auto good = value_->is_array() && value_->size() == 3 &&
                    std::all_of(value_->begin(), value_->end(), [](const nlohmann::json& x) {
                      return x.is_number() && std::isfinite(x.get<double>());
                    });
  if (!good) fail("expected an array of 3 numbers");
  return Vec3((*value_)[0].get<double>(), (*value_)[1].get<double>(), (*value_)[2].get<double>());
}

double JsonReader::positive() const {
  const double x = number();
  if (!(x > 0)) fail("must be > 0");
  return x;
}

double JsonReader::nonNegative() const {
  const double x = number();
  if (!(x >= 0)) fail("must be >= 0");
  return x;
}

double JsonReader::inInterval(double low, bool lowClosed, double high, bool highClosed) const {
  const double x = number();
  const bool above = lowClosed ? x >= low : x > low;
  const bool below = highClosed ? x <= high : x < high;
  if (!above || !below)
    fail("must be in " + std::string(lowClosed ? "[" : "(") + formatNumber(low) + ", " + formatNumber(high) +
         (highClosed ? "]" : ")"));
  return x;
}

}  // namespace fracviz
