#pragma once
// Gravity of the simulated world, the one copy for every model of it (the Kalman filter's
// prediction, the policy's balance, jump and flip plans).

namespace set {

constexpr double kGravityAcceleration = 9.81;  // m/s², |g| of assets/scene.xml (MuJoCo's default)

}  // namespace set
