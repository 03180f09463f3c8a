//! Boustro as a ROS 2 node without a ROS installation (`boustro-ros-node`, on
//! `ros2-client` and RustDDS): a `nav_msgs/OccupancyGrid` in, a coverage `nav_msgs/Path`
//! out, through the library's planning (the same calls as `boustro plan`). This library
//! holds the parts that need no network: the messages ([`msg`]), the check of samples
//! written before the node started ([`fresh`]), the map a message
//! becomes ([`map`]), a request's plan ([`plan`]) and the ROS 2 command-line arguments
//! and parameters ([`params`]). See docs/ros2.md.

#![deny(missing_docs)]
// no panics on user input: library code returns errors (see docs/testing.md)
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod fresh;
pub mod map;
pub mod msg;
pub mod params;
pub mod plan;
