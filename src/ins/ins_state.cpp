#include <fednav/ins/ins_state.hpp>

namespace fednav::ins {

NavState to_nav_state(const InsState& state) {
  NavState nav;
  nav.time = state.time;
  nav.T_world_body = SE3(state.R_nav_body, state.p_nav);
  nav.v_world = state.v_nav;
  return nav;
}

InsState from_nav_state(const NavState& nav) {
  InsState state;
  state.time = nav.time;
  state.R_nav_body = nav.T_world_body.rotation();
  state.p_nav = nav.T_world_body.translation();
  state.v_nav = nav.v_world;
  return state;
}

}  // namespace fednav::ins
