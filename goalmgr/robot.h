// The seam between the goal manager and a robot body: the executor runs primitives
// through this interface. The simulated Nao (nao/) implements it; a real robot
// backend would implement the same interface.
#ifndef SELFASSESS_GOALMGR_ROBOT_H_
#define SELFASSESS_GOALMGR_ROBOT_H_

#include <optional>
#include <stop_token>
#include <string>

#include "model/context.h"
#include "model/performance_model.h"
#include "model/signature.h"
#include "model/term.h"

namespace selfassess {

// What happened when a primitive ran.
struct PrimitiveResult {
  Outcome outcome = Outcome::kSuccess;
  double duration_s = 0.0;
  // Why it failed (empty on success): "HeadYaw stalled at 1.2 rad".
  std::string justification;
};

class Robot {
 public:
  virtual ~Robot() = default;

  // True when this body can run the primitive (known name, valid arguments).
  virtual bool CanExecute(const Signature& primitive) const = 0;

  // Runs one primitive to its end, taking its time on the robot's clock. When `stop`
  // is requested while it runs, it ends early with Outcome::kCanceled and the time
  // spent so far. Called from one thread at a time (the executor's).
  // REQUIRES: CanExecute(primitive).
  virtual PrimitiveResult Execute(const Signature& primitive, std::stop_token stop) = 0;

  // The situation as the robot perceives it now (floor, clutter, light, battery...).
  virtual Context CurrentContext() const = 0;

  // Observes whether `condition` holds now, for conditions the robot finds out by
  // perceiving (an `if` with `p:`). nullopt when this robot cannot observe it; the
  // executor then decides by its beliefs.
  virtual std::optional<bool> Observe(const Term& condition) = 0;
};

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_ROBOT_H_
