//! Choosing a reader and turning pixels into a [`Grid`].

use crate::error::utf8_error_at;
use crate::raster::{Raster, decode_raster, read_raster};
use crate::ros::{Occupancy, RosMapInfo, parse_ros_yaml};
use crate::{LoadError, MapMeta};
use boustro_grid::io::{MapError, ReadOptions, parse_ascii, parse_movingai};
use boustro_grid::{Cell, Grid, GridError};
use std::path::Path;

/// The map formats [`load`] reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// ROS map_server YAML plus the PGM or PNG image it names.
    Ros,
    /// A plain PNG or PGM image, one cell per pixel.
    Image,
    /// Moving AI `.map`.
    MovingAi,
    /// ASCII rows of `.` and `#`.
    Ascii,
}

impl Format {
    /// The format for a file name: `.yaml`/`.yml` ROS, `.png`/`.pgm`/`.pnm` image, `.map`
    /// Moving AI, `.txt`/`.ascii` ASCII.
    ///
    /// ```
    /// use boustro_io::Format;
    /// use std::path::Path;
    /// assert_eq!(Format::from_path(Path::new("maps/depot.YAML")), Some(Format::Ros));
    /// assert_eq!(Format::from_path(Path::new("grid.png")), Some(Format::Image));
    /// assert_eq!(Format::from_path(Path::new("h1.map")), Some(Format::MovingAi));
    /// assert_eq!(Format::from_path(Path::new("noext")), None);
    /// ```
    pub fn from_path(path: &Path) -> Option<Format> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "yaml" | "yml" => Some(Format::Ros),
            "png" | "pgm" | "pnm" => Some(Format::Image),
            "map" => Some(Format::MovingAi),
            "txt" | "ascii" => Some(Format::Ascii),
            _ => None,
        }
    }

    /// The format named `ros`, `image`, `movingai` (or `map`) or `ascii` (or `txt`).
    pub fn from_name(name: &str) -> Option<Format> {
        match name.to_ascii_lowercase().as_str() {
            "ros" | "yaml" => Some(Format::Ros),
            "image" | "png" | "pgm" => Some(Format::Image),
            "movingai" | "map" => Some(Format::MovingAi),
            "ascii" | "txt" => Some(Format::Ascii),
            _ => None,
        }
    }

    /// A short human name.
    pub fn name(self) -> &'static str {
        match self {
            Format::Ros => "ROS map_server",
            Format::Image => "image",
            Format::MovingAi => "Moving AI",
            Format::Ascii => "ASCII",
        }
    }
}

/// What unknown cells become.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum UnknownCells {
    /// Blocked: never plan through space nobody has seen (the default).
    #[default]
    Obstacle,
    /// Free.
    Free,
}

/// Options for [`load`].
#[derive(Clone, Debug, PartialEq)]
pub struct LoadOptions {
    /// Read as this format instead of choosing by extension.
    pub format: Option<Format>,
    /// What unknown cells become (ROS maps; transparent pixels of plain images).
    pub unknown: UnknownCells,
    /// Plain images: a pixel is free if its grey value is at least this (default
    /// [`LoadOptions::DEFAULT_FREE_THRESHOLD`]).
    pub free_threshold: u8,
    /// Metres per cell for formats that carry none (images, Moving AI, ASCII); with it the
    /// map gets a [`MapMeta`] with origin `[0, 0, 0]`. Ignored for ROS maps.
    pub resolution_m: Option<f64>,
    /// The largest number of cells accepted, checked before decoding.
    pub max_cells: u64,
}

impl LoadOptions {
    /// Default grey threshold of plain images: 250 of 255. Near-white is free; the grey
    /// of unknown space in ROS-style pictures (205) and anti-aliased edges are not.
    pub const DEFAULT_FREE_THRESHOLD: u8 = 250;
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            format: None,
            unknown: UnknownCells::Obstacle,
            free_threshold: Self::DEFAULT_FREE_THRESHOLD,
            resolution_m: None,
            max_cells: Grid::DEFAULT_CELL_LIMIT,
        }
    }
}

/// How the cells of a map were classified.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CellCounts {
    /// Free cells.
    pub free: usize,
    /// Obstacle cells.
    pub occupied: usize,
    /// Unknown cells (already made free or blocked by [`LoadOptions::unknown`]).
    pub unknown: usize,
}

/// A map read by [`load`]: the grid, where it is in the world, and how it was read.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedMap {
    /// The occupancy grid (unknown cells resolved by [`LoadOptions::unknown`]).
    pub grid: Grid,
    /// The map frame, when the format or the options give a resolution.
    pub meta: Option<MapMeta>,
    /// The format it was read as.
    pub format: Format,
    /// Free, occupied and unknown cells as read.
    pub counts: CellCounts,
    /// For ROS maps: the YAML's contents.
    pub ros: Option<RosMapInfo>,
}

/// Read a map of any supported format (see [`Format::from_path`]; without a known
/// extension the contents decide: a PNG or netpbm signature is an image, `type` starts
/// a Moving AI map, rows of `.` and `#` are ASCII).
///
/// ```
/// use boustro_io::{load, LoadOptions, Format};
/// let dir = std::env::temp_dir().join(format!("boustro-io-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// // a 3 x 2 PGM with a comment: 254 free, 205 unknown, 0 occupied
/// std::fs::write(dir.join("m.pgm"), b"P2\n# made by hand\n3 2\n255\n254 254 205\n0 254 254\n").unwrap();
/// std::fs::write(dir.join("m.yaml"), "image: m.pgm\nresolution: 0.1\norigin: [1, 2, 0]\n\
///     negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n").unwrap();
/// let map = load(&dir.join("m.yaml"), &LoadOptions::default()).unwrap();
/// assert_eq!(map.format, Format::Ros);
/// assert_eq!(map.grid.to_ascii(), "..#\n#..\n");
/// assert_eq!((map.counts.free, map.counts.occupied, map.counts.unknown), (4, 1, 1));
/// assert_eq!(map.meta.unwrap().origin, [1.0, 2.0, 0.0]);
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn load(path: &Path, opts: &LoadOptions) -> Result<LoadedMap, LoadError> {
    let format = match opts.format.or_else(|| Format::from_path(path)) {
        Some(f) => f,
        None => sniff(path)?,
    };
    let with_resolution = |grid: Grid, counts: CellCounts| -> Result<LoadedMap, LoadError> {
        let meta = match opts.resolution_m {
            Some(r) if r.is_finite() && r > 0.0 => Some(MapMeta::new(r, [0.0, 0.0, 0.0])),
            Some(r) => {
                return Err(LoadError::BadOption(format!(
                    "resolution {r} (expected metres per cell, a number greater than 0)"
                )));
            }
            None => None,
        };
        Ok(LoadedMap {
            grid,
            meta,
            format,
            counts,
            ros: None,
        })
    };
    match format {
        Format::Ros => load_ros(path, opts),
        Format::Image => {
            let raster = read_raster(path, opts.max_cells)?;
            let (grid, counts) = image_grid(&raster, opts, path)?;
            with_resolution(grid, counts)
        }
        Format::MovingAi | Format::Ascii => {
            let bytes = read_text_bytes(path)?;
            let text = utf8(&bytes, path)?;
            let ro = ReadOptions {
                max_cells: opts.max_cells,
            };
            let grid = if format == Format::MovingAi {
                parse_movingai(text, path, ro)?
            } else {
                parse_ascii(text, path, ro)?
            };
            let counts = CellCounts {
                free: grid.free_count(),
                occupied: grid.obstacle_count(),
                unknown: 0,
            };
            with_resolution(grid, counts)
        }
    }
}

fn read_text_bytes(path: &Path) -> Result<Vec<u8>, LoadError> {
    std::fs::read(path).map_err(|source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    })
}

fn utf8<'a>(bytes: &'a [u8], path: &Path) -> Result<&'a str, LoadError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let (line, column) = utf8_error_at(bytes, &e);
        LoadError::Map(MapError::Parse {
            path: path.to_path_buf(),
            line,
            column,
            message: "the file is not UTF-8 text (expected a text map)".into(),
        })
    })
}

fn sniff(path: &Path) -> Result<Format, LoadError> {
    let bytes = read_text_bytes(path)?;
    let f = if bytes.starts_with(b"\x89PNG")
        || (bytes.first() == Some(&b'P') && bytes.get(1).is_some_and(|b| (b'1'..=b'7').contains(b)))
    {
        Format::Image
    } else if bytes.starts_with(b"type") {
        Format::MovingAi
    } else if !bytes.is_empty()
        && bytes
            .iter()
            .all(|b| matches!(b, b'.' | b'#' | b'\n' | b'\r'))
    {
        Format::Ascii
    } else if bytes.starts_with(b"image:") {
        Format::Ros
    } else {
        return Err(LoadError::Map(MapError::UnknownFormat {
            path: path.to_path_buf(),
        }));
    };
    Ok(f)
}

fn grid_for(raster: &Raster, opts: &LoadOptions, path: &Path) -> Result<Grid, LoadError> {
    Grid::try_new(raster.height as u64, raster.width as u64, opts.max_cells).map_err(|e| match e {
        GridError::TooLarge { .. } => LoadError::TooLarge {
            path: path.to_path_buf(),
            rows: raster.height as u64,
            cols: raster.width as u64,
            limit: opts.max_cells,
        },
        other => LoadError::Image {
            path: path.to_path_buf(),
            message: other.to_string(),
        },
    })
}

/// Fill `grid` from per-pixel classes, row-major.
fn fill(
    grid: &mut Grid,
    classes: impl Iterator<Item = Occupancy>,
    unknown: UnknownCells,
) -> CellCounts {
    let cols = grid.cols().max(1);
    let mut counts = CellCounts::default();
    for (i, class) in classes.enumerate() {
        let free = match class {
            Occupancy::Free => {
                counts.free += 1;
                true
            }
            Occupancy::Occupied => {
                counts.occupied += 1;
                false
            }
            Occupancy::Unknown => {
                counts.unknown += 1;
                unknown == UnknownCells::Free
            }
        };
        if free {
            let cell = Cell::new((i / cols as usize) as u32, (i % cols as usize) as u32);
            grid.set_free(cell, true);
        }
    }
    counts
}

/// Plain images: luminance (ITU-R BT.601) of colour pixels, the grey value of grey ones;
/// free if at least the threshold; alpha 0 is unknown.
fn image_grid(
    raster: &Raster,
    opts: &LoadOptions,
    path: &Path,
) -> Result<(Grid, CellCounts), LoadError> {
    let mut grid = grid_for(raster, opts, path)?;
    let threshold = opts.free_threshold as f64;
    let classes = raster.pixels().map(|(colour, alpha)| {
        if alpha == Some(0) {
            return Occupancy::Unknown;
        }
        let grey = match colour {
            [r, g, b] => 0.299 * *r as f64 + 0.587 * *g as f64 + 0.114 * *b as f64,
            [l] => *l as f64,
            _ => 0.0,
        };
        // luminance of a pure white pixel is 255 up to rounding
        if grey + 1e-9 >= threshold {
            Occupancy::Free
        } else {
            Occupancy::Occupied
        }
    });
    let counts = fill(&mut grid, classes, opts.unknown);
    Ok((grid, counts))
}

fn load_ros(path: &Path, opts: &LoadOptions) -> Result<LoadedMap, LoadError> {
    let meta = std::fs::metadata(path).map_err(|source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    if meta.len() > crate::ros::MAX_YAML_BYTES {
        return Err(LoadError::Yaml {
            path: path.to_path_buf(),
            line: None,
            column: None,
            message: format!(
                "{} bytes is too large for a map YAML (expected at most {} bytes)",
                meta.len(),
                crate::ros::MAX_YAML_BYTES
            ),
        });
    }
    let bytes = read_text_bytes(path)?;
    let text = std::str::from_utf8(&bytes).map_err(|e| {
        let (line, column) = utf8_error_at(&bytes, &e);
        LoadError::Yaml {
            path: path.to_path_buf(),
            line: Some(line as u64),
            column: Some(column as u64),
            message: "the file is not UTF-8 text (expected a ROS map_server YAML)".into(),
        }
    })?;
    let info = parse_ros_yaml(text, path)?;
    let raster = match read_raster(&info.image, opts.max_cells) {
        Err(LoadError::Io { source, .. }) => {
            return Err(LoadError::MissingImage {
                yaml: path.to_path_buf(),
                image: info.image.clone(),
                source,
            });
        }
        other => other?,
    };
    ros_map(info, &raster, opts)
}

/// A ROS map from the text of its YAML and the bytes of its image, without touching the
/// file system: what [`load`] does for a `.yaml` once both files are read. `yaml_path`
/// names the YAML in errors (and the image, resolved against its folder).
///
/// ```
/// use boustro_io::{load_ros_from_bytes, LoadOptions};
/// use std::path::Path;
/// let yaml = "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\n\
///     occupied_thresh: 0.65\nfree_thresh: 0.196\n";
/// let map = load_ros_from_bytes(yaml, Path::new("m.yaml"), b"P2\n2 1\n255\n254 0\n",
///     &LoadOptions::default()).unwrap();
/// assert_eq!(map.grid.to_ascii(), ".#\n");
/// ```
pub fn load_ros_from_bytes(
    yaml: &str,
    yaml_path: &Path,
    image: &[u8],
    opts: &LoadOptions,
) -> Result<LoadedMap, LoadError> {
    let info = parse_ros_yaml(yaml, yaml_path)?;
    let raster = decode_raster(image, &info.image, opts.max_cells)?;
    ros_map(info, &raster, opts)
}

/// A plain PNG or PGM image from its bytes, as [`load`] reads an image file; `path`
/// names it in errors.
///
/// ```
/// use boustro_io::{load_image_from_bytes, LoadOptions};
/// use std::path::Path;
/// let map = load_image_from_bytes(b"P2\n3 1\n255\n255 0 255\n", Path::new("m.pgm"),
///     &LoadOptions::default()).unwrap();
/// assert_eq!(map.grid.to_ascii(), ".#.\n");
/// assert!(load_image_from_bytes(b"P5\n3 1\n255\n", Path::new("t.pgm"),
///     &LoadOptions::default()).is_err());
/// ```
pub fn load_image_from_bytes(
    bytes: &[u8],
    path: &Path,
    opts: &LoadOptions,
) -> Result<LoadedMap, LoadError> {
    let raster = decode_raster(bytes, path, opts.max_cells)?;
    let (grid, counts) = image_grid(&raster, opts, path)?;
    Ok(LoadedMap {
        grid,
        meta: None,
        format: Format::Image,
        counts,
        ros: None,
    })
}

fn ros_map(info: RosMapInfo, raster: &Raster, opts: &LoadOptions) -> Result<LoadedMap, LoadError> {
    let mut grid = grid_for(raster, opts, &info.image)?;
    let classes = raster
        .pixels()
        .map(|(colour, alpha)| info.classify(info.pixel_mean(colour, alpha), alpha));
    let counts = fill(&mut grid, classes, opts.unknown);
    Ok(LoadedMap {
        grid,
        meta: Some(MapMeta::new(info.resolution, info.origin)),
        format: Format::Ros,
        counts,
        ros: Some(info),
    })
}
