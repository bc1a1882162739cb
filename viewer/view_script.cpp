#include "viewer/view_script.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "core/util/error.h"

namespace brt {
namespace {

using Kind = ViewEvent::Kind;

struct Grammar {
  Kind kind;
  int numbers;           // how many numbers follow
  const char* switches;  // or the two words of a switch ("off on"), or null
  const char* meaning;   // for messages
};

const std::map<std::string, Grammar>& grammar() {
  static const std::map<std::string, Grammar> g = {
      {"orbit", {Kind::orbit, 2, nullptr, "yaw and pitch degrees"}},
      {"pan", {Kind::pan, 2, nullptr, "two fractions of the image height (right, up)"}},
      {"dolly", {Kind::dolly, 1, nullptr, "a factor > 0 of the distance to look_at"}},
      {"turn", {Kind::turn, 1, nullptr, "the environment's turn in degrees"}},
      {"votf", {Kind::votf, 0, "off on", "on or off"}},
      {"aa", {Kind::aa, 0, "off on", "on or off"}},
      {"mode", {Kind::mode, 0, "brt path", "brt or path"}},
      {"exposure", {Kind::exposure, 1, nullptr, "a display scale > 0"}},
      {"controls", {Kind::controls, 0, "off on", "on or off"}},
      {"frames", {Kind::frames, 1, nullptr, "a whole number of frames >= 1"}},
      {"save", {Kind::save, 0, nullptr, "a file name without extension"}},
      {"quit", {Kind::quit, 0, nullptr, "nothing"}},
  };
  return g;
}

std::string known_words() {
  std::string out;
  for (const auto& [word, g] : grammar()) out += (out.empty() ? "" : ", ") + word;
  return out;
}

ViewEvent parse_line(const std::string& word, std::istringstream& rest, const std::string& where) {
  const auto found = grammar().find(word);
  if (found == grammar().end())
    throw Error(fmt::format("{}: unknown event '{}' (expected one of {})", where, word, known_words()));
  const Grammar& g = found->second;
  ViewEvent e;
  e.kind = g.kind;
  const auto fail = [&] { return Error(fmt::format("{}: '{}' expects {}", where, word, g.meaning)); };
  if (g.kind == Kind::save && !(rest >> e.name)) throw fail();
  if (g.switches) {
    std::string value;
    std::istringstream words(g.switches);
    std::string off, on;
    words >> off >> on;
    if (!(rest >> value) || (value != off && value != on)) throw fail();
    e.on = value == on;
  }
  double* numbers[2] = {&e.a, &e.b};
  for (int i = 0; i < g.numbers; ++i)
    if (!(rest >> *numbers[i]) || !std::isfinite(*numbers[i])) throw fail();
  std::string extra;
  if (rest >> extra)
    throw Error(fmt::format("{}: '{}' expects {}; '{}' is one word too many", where, word, g.meaning, extra));
  const bool positive = g.kind == Kind::dolly || g.kind == Kind::exposure;
  if ((positive && !(e.a > 0)) || (g.kind == Kind::frames && !(e.a >= 1 && e.a == std::floor(e.a) && e.a <= 1e6)))
    throw fail();
  return e;
}

}  // namespace

std::vector<ViewEvent> read_view_script(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: cannot read the script", path));
  std::vector<ViewEvent> events;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    text = text.substr(0, text.find('#'));
    std::istringstream words(text);
    std::string word;
    if (!(words >> word)) continue;
    ViewEvent e = parse_line(word, words, fmt::format("{}:{}", path, line));
    e.line = line;
    events.push_back(std::move(e));
  }
  return events;
}

}  // namespace brt
