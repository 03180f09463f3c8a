//! Arbitrary text as a ROS map_server YAML, with a fixed small PGM as its image: an error
//! or a map, never a panic, and every error is one line.
#![no_main]

use boustro::robot::{LoadOptions, load_ros_from_bytes, ros::parse_ros_yaml};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

/// 4 x 3 pixels: free 254, occupied 0, unknown 205; with a comment, as map_saver writes.
const PGM: &[u8] =
    b"P2\n# CREATOR: fuzz\n4 3\n255\n254 254 0 205\n254 0 254 254\n205 254 254 254\n";

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("maps/fuzz.yaml");
    match parse_ros_yaml(text, path) {
        Ok(info) => {
            assert!(info.resolution.is_finite() && info.resolution > 0.0);
            assert!(info.free_thresh <= info.occupied_thresh);
        }
        Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
    }
    match load_ros_from_bytes(text, path, PGM, &LoadOptions::default()) {
        Ok(map) => {
            assert_eq!((map.grid.rows(), map.grid.cols()), (3, 4));
            let c = map.counts;
            assert_eq!(c.free + c.occupied + c.unknown, 12);
        }
        Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
    }
});
