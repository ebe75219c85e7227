//! The tables of the workspace's FMUs.

pub mod quarter_car;
pub mod road_profile;
pub mod rover_chassis;
pub mod rover_corner;
pub mod shared;
pub mod wheel;
