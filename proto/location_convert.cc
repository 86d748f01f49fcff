#include "proto/location_convert.h"

namespace bdx {

namespace pb = bearingdx::v1;

pb::Location LocationToProto(Location location) {
  switch (location) {
    case Location::kNone:
      return pb::LOCATION_NONE;
    case Location::kInnerRace:
      return pb::LOCATION_INNER_RACE;
    case Location::kOuterRace:
      return pb::LOCATION_OUTER_RACE;
    case Location::kBall:
      return pb::LOCATION_BALL;
  }
  return pb::LOCATION_UNSPECIFIED;
}

bool LocationFromProto(int value, Location* location) {
  switch (value) {
    case pb::LOCATION_NONE:
      *location = Location::kNone;
      return true;
    case pb::LOCATION_INNER_RACE:
      *location = Location::kInnerRace;
      return true;
    case pb::LOCATION_OUTER_RACE:
      *location = Location::kOuterRace;
      return true;
    case pb::LOCATION_BALL:
      *location = Location::kBall;
      return true;
    default:
      return false;
  }
}

}  // namespace bdx
