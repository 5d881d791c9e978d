#include "hw/drive_types.h"

namespace autochair::hw {

const char* DriveFaultName(DriveFault fault) {
  switch (fault) {
    case DriveFault::kNone:
      return "none";
    case DriveFault::kBoardSilent:
      return "board_silent";
    case DriveFault::kBoardFault:
      return "board_fault";
    case DriveFault::kEncoderFrozen:
      return "encoder_frozen";
    case DriveFault::kEncoderJump:
      return "encoder_jump";
    case DriveFault::kLinkError:
      return "link_error";
    case DriveFault::kContact:
      return "contact";
  }
  return "unknown";
}

}  // namespace autochair::hw
