#include "engine/core/location.h"

#include <algorithm>
#include <cctype>
#include <string>

namespace bdx {

std::string_view LocationToString(Location loc) {
  switch (loc) {
    case Location::kNone:
      return "none";
    case Location::kInnerRace:
      return "inner";
    case Location::kOuterRace:
      return "outer";
    case Location::kBall:
      return "ball";
  }
  return "none";
}

bool LocationFromString(std::string_view s, Location* out) {
  std::string l(s);
  std::transform(l.begin(), l.end(), l.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (l == "none" || l == "normal" || l == "healthy")
    *out = Location::kNone;
  else if (l == "inner")
    *out = Location::kInnerRace;
  else if (l == "outer")
    *out = Location::kOuterRace;
  else if (l == "ball")
    *out = Location::kBall;
  else
    return false;
  return true;
}

}  // namespace bdx
