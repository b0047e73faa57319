//! Kinematics: rigid transforms and the elementary frames ([`transform`]); the numeric frames of a description —
//! joint transforms, joint axes, link frames ([`frames`]); the joint frames in which the base parameters are
//! grouped, and standard parameters moved between frames ([`joint_frames`]); symbolic link transforms, partial
//! velocities and partial angular velocities ([`symbolic`]).

pub mod frames;
pub mod joint_frames;
pub mod symbolic;
pub mod transform;

pub use frames::{joint_axis_in_parent, joint_transform, link_frames, tip_frame, tip_jacobian};
pub use joint_frames::{JointFrame, joint_frame_chain};
pub use symbolic::{Kinematics, KinematicsError, LinkTransform, SymbolTable};
pub use transform::{Rotation, Transform, axis_rotation};
