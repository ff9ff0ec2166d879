#include <fednav/fusion/state_layout.hpp>

namespace fednav::fusion {

InsLayout make_ins_layout(ins::ErrorModelKind kind) {
  InsLayout layout;
  layout.kind = kind;
  if (kind == ins::ErrorModelKind::k12) {
    layout.size = ins::err12::kSize;
    layout.position = {ins::err12::kPosE, ins::err12::kPosN};
    layout.velocity = {ins::err12::kVelE, ins::err12::kVelN};
    layout.attitude = ins::err12::kPhiE;
  } else {
    layout.size = ins::err15::kSize;
    layout.position = {ins::err15::kPos, ins::err15::kPos + 1, ins::err15::kPos + 2};
    layout.velocity = {ins::err15::kVel, ins::err15::kVel + 1, ins::err15::kVel + 2};
    layout.attitude = ins::err15::kAtt;
  }
  return layout;
}

}  // namespace fednav::fusion
