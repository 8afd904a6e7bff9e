// teleop_command.h: fw-teleop's command language (command line and script files): one command
// per line, `name field=value ...`; errors name the line, the command and the field.
//
//   heartbeat | stand | stop | estop | reset
//   walk vx=0.3 [vy=0] [wz=0] [step_time=0] [distance=0]            (m/s, rad/s, s, m)
//   footsteps SIDE:X:Y[:YAW[:DURATION[:Z]]] ...                       (SIDE left|right, m, rad, s)
//   reach hand=left|right x= y= z= [qw=1 qx=0 qy=0 qz=0] [orient=no] [duration=0]
//   wait SECONDS                                                      (heartbeats and status go on)
//   until FIELD=VALUE [TIMEOUT_S]   wait for a status showing it (FIELD: mode, behaviour, walk,
//                                   startup, channel, stop, trip, estimate; timeout default 30 s)
//   # comment, blank lines ignored
#pragma once

#include <string>
#include <vector>

#include "firmware/operator/operator_message.h"

namespace fw::teleop {

struct TeleopStep {
  bool is_wait = false;
  double wait_s = 0.0;  // wait: the time; until: the timeout
  bool is_until = false;
  std::string until_field, until_value;
  op::Command command;  // type and fields (seq is set when sent)
  int line = 0;
};

// Parses one command from its tokens. true and *step, or false with *error naming the field
// ("walk: vx: 'fast' is not a finite number").
bool ParseTeleopCommand(const std::vector<std::string>& tokens, TeleopStep* step, std::string* error);

// Parses a script (one command per line). true and *steps, or false with *error
// ("script.txt:3: walk: unknown field 'vz' (vx, vy, wz, step_time, distance)").
bool ParseTeleopScript(const std::string& text, const std::string& name, std::vector<TeleopStep>* steps,
                       std::string* error);

}  // namespace fw::teleop
