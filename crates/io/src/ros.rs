//! ROS map_server YAML: the keys, their checks, and the pixel arithmetic of map_server.

use crate::LoadError;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// How map_server turns pixel values into occupancy (the YAML's `mode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RosMode {
    /// Occupied, free or unknown by the two thresholds (the default).
    #[default]
    Trinary,
    /// Like trinary, but values between the thresholds are graded occupancy (here:
    /// unknown, since a coverage grid is binary), and any transparency means unknown.
    Scale,
    /// The (negated) pixel value is the occupancy in percent, 0 to 100; above 100
    /// (ROS writes 255 for -1) is unknown. The thresholds still decide free and occupied.
    Raw,
}

impl RosMode {
    /// The name used in the YAML.
    pub fn name(self) -> &'static str {
        match self {
            RosMode::Trinary => "trinary",
            RosMode::Scale => "scale",
            RosMode::Raw => "raw",
        }
    }
}

/// What one pixel means.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Occupancy {
    /// Free space.
    Free,
    /// An obstacle.
    Occupied,
    /// Not known (not scanned, or between the thresholds).
    Unknown,
}

/// The contents of a ROS map_server YAML file, checked.
///
/// ```
/// use boustro_io::ros::{parse_ros_yaml, RosMode};
/// use std::path::Path;
/// let text = "image: map.pgm\nresolution: 0.05\norigin: [-10, -10.0, 0]\nnegate: 0\n\
///             occupied_thresh: 0.65\nfree_thresh: 0.196\n";
/// let info = parse_ros_yaml(text, Path::new("maps/map.yaml")).unwrap();
/// assert_eq!(info.image, Path::new("maps/map.pgm"));
/// assert_eq!(info.origin, [-10.0, -10.0, 0.0]);
/// assert_eq!(info.mode, RosMode::Trinary);
///
/// let err = parse_ros_yaml("image: map.pgm\nresolution: -0.05\n", Path::new("m.yaml")).unwrap_err();
/// assert_eq!(err.to_string(),
///     "m.yaml: `resolution` is -0.05 (expected metres per pixel, a number greater than 0)");
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct RosMapInfo {
    /// The image file, resolved against the YAML's folder.
    pub image: PathBuf,
    /// Metres per pixel (> 0).
    pub resolution: f64,
    /// `[x, y, yaw]` of the lower-left pixel's corner.
    pub origin: [f64; 3],
    /// Whether black means free (`negate: 1`).
    pub negate: bool,
    /// Occupancy above this is an obstacle.
    pub occupied_thresh: f64,
    /// Occupancy below this is free.
    pub free_thresh: f64,
    /// How pixels become occupancy.
    pub mode: RosMode,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Flag {
    Int(i64),
    Bool(bool),
}

#[derive(Deserialize)]
struct RawYaml {
    image: Option<String>,
    resolution: Option<f64>,
    origin: Option<Vec<f64>>,
    negate: Option<Flag>,
    occupied_thresh: Option<f64>,
    free_thresh: Option<f64>,
    mode: Option<String>,
}

/// The largest YAML file accepted (a map YAML is a few hundred bytes).
pub const MAX_YAML_BYTES: u64 = 1 << 20;

fn bad(path: &Path, key: &'static str, message: String) -> LoadError {
    LoadError::BadKey {
        path: path.to_path_buf(),
        key,
        message,
    }
}

fn missing(path: &Path, key: &'static str, expected: &str) -> LoadError {
    bad(
        path,
        key,
        format!("missing key `{key}` (expected {expected}, as ROS map_server requires)"),
    )
}

/// Parse the text of a ROS map_server YAML file. `path` names it in errors and is the
/// base for the relative `image` path. Unknown keys are ignored; every key map_server
/// needs must be present (`mode` is optional, trinary by default).
pub fn parse_ros_yaml(text: &str, path: &Path) -> Result<RosMapInfo, LoadError> {
    if text.trim().is_empty() {
        return Err(LoadError::Yaml {
            path: path.to_path_buf(),
            line: Some(1),
            column: Some(1),
            message: "empty file (expected a ROS map_server YAML with `image`, `resolution`, `origin`, ...)".into(),
        });
    }
    let raw: RawYaml = serde_saphyr::from_str(text).map_err(|e| {
        let loc = e.location();
        let message = e.without_snippet().to_string();
        // keep it to one line, without the parser's own position suffix
        let mut message = message.lines().next().unwrap_or("invalid YAML").trim().to_string();
        if let Some(i) = message.find(" at line ") {
            message.truncate(i);
        }
        LoadError::Yaml {
            path: path.to_path_buf(),
            line: loc.map(|l| l.line()).filter(|&l| l > 0),
            column: loc.map(|l| l.column()).filter(|&c| c > 0),
            message: format!(
                "invalid map YAML: {message} (expected a ROS map_server YAML mapping of image, resolution, origin, negate, occupied_thresh, free_thresh)"
            ),
        }
    })?;
    let image = raw.image.ok_or_else(|| {
        missing(
            path,
            "image",
            "the image file, for example `image: map.pgm`",
        )
    })?;
    if image.trim().is_empty() {
        return Err(bad(
            path,
            "image",
            "`image` is empty (expected the image file name)".into(),
        ));
    }
    let dir = path.parent().unwrap_or(Path::new(""));
    let image = dir.join(image.trim());
    let resolution = raw.resolution.ok_or_else(|| {
        missing(
            path,
            "resolution",
            "metres per pixel, for example `resolution: 0.05`",
        )
    })?;
    if !(resolution.is_finite() && resolution > 0.0) {
        return Err(bad(
            path,
            "resolution",
            format!(
                "`resolution` is {resolution} (expected metres per pixel, a number greater than 0)"
            ),
        ));
    }
    let origin = raw
        .origin
        .ok_or_else(|| missing(path, "origin", "`origin: [x, y, yaw]`"))?;
    let origin: [f64; 3] = match origin.as_slice() {
        &[x, y, yaw] if x.is_finite() && y.is_finite() && yaw.is_finite() => [x, y, yaw],
        other => {
            return Err(bad(
                path,
                "origin",
                format!(
                    "`origin` has {} values {other:?} (expected three finite numbers [x, y, yaw])",
                    other.len()
                ),
            ));
        }
    };
    let negate = match raw
        .negate
        .ok_or_else(|| missing(path, "negate", "`negate: 0` or `negate: 1`"))?
    {
        Flag::Int(0) | Flag::Bool(false) => false,
        Flag::Int(1) | Flag::Bool(true) => true,
        Flag::Int(n) => {
            return Err(bad(
                path,
                "negate",
                format!("`negate` is {n} (expected 0 or 1)"),
            ));
        }
    };
    let thresh = |v: Option<f64>, key: &'static str, example: &str| -> Result<f64, LoadError> {
        let v = v.ok_or_else(|| missing(path, key, example))?;
        if !(0.0..=1.0).contains(&v) {
            return Err(bad(
                path,
                key,
                format!("`{key}` is {v} (expected an occupancy probability between 0 and 1)"),
            ));
        }
        Ok(v)
    };
    let occupied_thresh = thresh(
        raw.occupied_thresh,
        "occupied_thresh",
        "`occupied_thresh: 0.65`",
    )?;
    let free_thresh = thresh(raw.free_thresh, "free_thresh", "`free_thresh: 0.196`")?;
    if free_thresh > occupied_thresh {
        return Err(bad(
            path,
            "free_thresh",
            format!(
                "`free_thresh` {free_thresh} is above `occupied_thresh` {occupied_thresh} (expected free_thresh <= occupied_thresh)"
            ),
        ));
    }
    let mode = match raw.mode.as_deref().map(str::trim) {
        None | Some("trinary") => RosMode::Trinary,
        Some("scale") => RosMode::Scale,
        Some("raw") => RosMode::Raw,
        Some(other) => {
            return Err(bad(
                path,
                "mode",
                format!("`mode` is {other:?} (expected trinary, scale or raw)"),
            ));
        }
    };
    Ok(RosMapInfo {
        image,
        resolution,
        origin,
        negate,
        occupied_thresh,
        free_thresh,
        mode,
    })
}

impl RosMapInfo {
    /// What map_server makes of one pixel, with the same arithmetic: the mean of the colour
    /// channels (`channel_sum / channels`; in trinary mode the alpha channel, if the image
    /// has one, is averaged in too, as map_server does), negated if `negate`, then
    /// `p = (255 - mean) / 255` compared with the thresholds.
    ///
    /// `colour_mean` is [`RosMapInfo::pixel_mean`] of the pixel; `alpha` is `None` for an
    /// image without an alpha channel.
    ///
    /// ```
    /// use boustro_io::ros::{parse_ros_yaml, Occupancy};
    /// use std::path::Path;
    /// let yaml = |free: f64| format!("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n\
    ///     negate: 0\noccupied_thresh: 0.65\nfree_thresh: {free}\n");
    /// let turtlebot = parse_ros_yaml(&yaml(0.196), Path::new("t.yaml")).unwrap();
    /// let depot = parse_ros_yaml(&yaml(0.25), Path::new("d.yaml")).unwrap();
    /// // grey 205: p = 50/255 = 0.1961 is unknown with free_thresh 0.196, free with 0.25
    /// assert_eq!(turtlebot.classify(205.0, None), Occupancy::Unknown);
    /// assert_eq!(depot.classify(205.0, None), Occupancy::Free);
    /// assert_eq!(depot.classify(254.0, None), Occupancy::Free);
    /// assert_eq!(depot.classify(0.0, None), Occupancy::Occupied);
    /// ```
    pub fn classify(&self, colour_mean: f64, alpha: Option<u8>) -> Occupancy {
        let mean = colour_mean;
        if self.mode == RosMode::Scale && alpha.is_some_and(|a| a < 255) {
            return Occupancy::Unknown;
        }
        let v = if self.negate { 255.0 - mean } else { mean };
        if self.mode == RosMode::Raw {
            if v > 100.0 {
                return Occupancy::Unknown;
            }
            let p = v / 100.0;
            return self.by_threshold(p);
        }
        self.by_threshold((255.0 - v) / 255.0)
    }

    fn by_threshold(&self, p: f64) -> Occupancy {
        if p > self.occupied_thresh {
            Occupancy::Occupied
        } else if p < self.free_thresh {
            Occupancy::Free
        } else {
            Occupancy::Unknown
        }
    }

    /// The channel mean map_server uses for a pixel: colour channels (one for grey, three
    /// for RGB), plus alpha in trinary mode when the image has alpha.
    pub fn pixel_mean(&self, colour: &[u8], alpha: Option<u8>) -> f64 {
        let mut sum: u32 = colour.iter().map(|&c| c as u32).sum();
        let mut n = colour.len() as u32;
        if let (RosMode::Trinary, Some(a)) = (self.mode, alpha) {
            sum += a as u32;
            n += 1;
        }
        if n == 0 { 0.0 } else { sum as f64 / n as f64 }
    }
}
