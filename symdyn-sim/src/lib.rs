//! Simulator for robot arms on any [`symdyn_model::RobotModel`]: the rigid body with the true parameters, DC-motor
//! drives with analog PI current loops, D/A converters, encoders and saturation, integrated by RK4 (fixed step) or an
//! error-controlled step, with a sampled-data controller (`symdyn_control::Controller`) under zero-order hold.
