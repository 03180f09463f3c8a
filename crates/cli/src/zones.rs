//! Zones and poses on the command line: `--region`, `--keepout`, `--stay-inside`,
//! `--start-pose`, `--end-pose` and `--end`, read onto the planned grid.

use crate::robot::Prepared;
use anyhow::{Result, anyhow, bail};
use boustro::robot::PoseError;
use boustro::robot::zones::{CellMask, ZoneKind, load_zone};
use boustro::{Cell, Zones};
use std::path::{Path, PathBuf};

/// Options of `plan` and `resume` for what to cover and where to start and end.
#[derive(clap::Args, Debug, Default, Clone)]
#[command(next_help_heading = "Zones and poses")]
pub struct ZoneArgs {
    /// Cover only this area: GeoJSON (Polygon or MultiPolygon in map-frame metres, holes
    /// allowed), a ROS YAML + PGM mask, or an image of the map's size; marked cells are
    /// those a map would call occupied (black). A planned cell is in the region when all
    /// its map cells are.
    #[arg(long, value_name = "FILE")]
    pub region: Option<PathBuf>,
    /// Never enter this area, not even in transit: a Nav2 keep-out mask (ROS YAML + PGM,
    /// resampled conservatively), an image of the map's size, or GeoJSON polygons. A
    /// planned cell touching a forbidden map cell is forbidden. May be given more than
    /// once.
    #[arg(long, value_name = "FILE")]
    pub keepout: Vec<PathBuf>,
    /// With --region: transit stays inside the region too.
    #[arg(long, requires = "region")]
    pub stay_inside: bool,
    /// Start at the map-frame position X,Y (metres): the planned cell holding it, or the
    /// nearest free one within one tool width. With --robots K, give it K times.
    #[arg(long, value_name = "X,Y", value_parser = parse_point, conflicts_with = "start")]
    pub start_pose: Vec<(f64, f64)>,
    /// End at the map-frame position X,Y (a dock), chosen like --start-pose; `best` plans
    /// the way there with the rest of the walk.
    #[arg(long, value_name = "X,Y", value_parser = parse_point, conflicts_with_all = ["end", "return_home"])]
    pub end_pose: Option<(f64, f64)>,
    /// End at the planned cell ROW,COL.
    #[arg(long, value_name = "ROW,COL", value_parser = crate::parse_cell, conflicts_with = "return_home")]
    pub end: Option<Cell>,
}

impl ZoneArgs {
    /// The zone files read, with their flags (inputs that no output may overwrite).
    pub fn inputs(&self) -> Vec<(String, PathBuf)> {
        let mut v: Vec<(String, PathBuf)> = self
            .region
            .iter()
            .map(|p| (format!("the --region file {}", p.display()), p.clone()))
            .collect();
        v.extend(
            self.keepout
                .iter()
                .map(|p| (format!("the --keepout file {}", p.display()), p.clone())),
        );
        v
    }

    /// Read the zone files onto the planned grid of `p`.
    pub fn zones(&self, p: &Prepared) -> Result<Zones> {
        let read = |path: &Path, kind: ZoneKind| -> Result<Vec<bool>> {
            Ok(read_planned(path, kind, p)?.as_slice().to_vec())
        };
        let region = match &self.region {
            Some(path) => {
                let r = read(path, ZoneKind::Region)?;
                let grid = p.grid();
                if !(0..grid.len()).any(|i| r[i] && grid.is_free_index(i)) {
                    bail!(
                        "{}: the region holds no free planned cell (expected a region over free space, at least one tool footprint wide)",
                        path.display()
                    );
                }
                Some(r)
            }
            None => None,
        };
        let mut keepout: Option<Vec<bool>> = None;
        for path in &self.keepout {
            let k = read(path, ZoneKind::Keepout)?;
            keepout = Some(match keepout {
                None => k,
                Some(mut all) => {
                    for (a, b) in all.iter_mut().zip(k) {
                        *a |= b;
                    }
                    all
                }
            });
        }
        Ok(Zones {
            region,
            keepout,
            stay_inside: self.stay_inside,
        })
    }

    /// The end cell asked for (`--end` or `--end-pose`), if any.
    pub fn end_cell(&self, p: &Prepared, zones: &Zones, map: &Path) -> Result<Option<Cell>> {
        match (self.end, self.end_pose) {
            (Some(c), _) => Ok(Some(c)),
            (None, Some((x, y))) => {
                pose_cell(p, zones, x, y, "--end-pose", &self.label(map)).map(Some)
            }
            (None, None) => Ok(None),
        }
    }

    /// The map with the zone files it is planned under, to name in an error:
    /// `map.yaml`, or `map.yaml with --keepout k.geojson`.
    pub fn label(&self, map: &Path) -> String {
        let mut s = map.display().to_string();
        let mut first = true;
        let files = self
            .region
            .iter()
            .map(|r| ("--region", r))
            .chain(self.keepout.iter().map(|k| ("--keepout", k)));
        for (flag, f) in files {
            s.push_str(if first { " with " } else { " " });
            first = false;
            s.push_str(&format!("{flag} {}", f.display()));
        }
        s
    }
}

/// A zone file of `kind` read on the map of `p` and put onto its planned grid (the same
/// cells without a reduction).
pub(crate) fn read_planned(path: &Path, kind: ZoneKind, p: &Prepared) -> Result<CellMask> {
    let fine = load_zone(
        path,
        kind,
        p.fine.grid.rows(),
        p.fine.grid.cols(),
        p.fine.meta.as_ref(),
    )?;
    Ok(match &p.reduced {
        Some(r) => fine.on_planned(kind, r),
        None => fine,
    })
}

/// `X,Y` in metres.
pub(crate) fn parse_point(text: &str) -> Result<(f64, f64), String> {
    let err =
        || format!("{text:?} is not a position (expected X,Y in metres, for example 1.5,-0.25)");
    let (x, y) = text.split_once(',').ok_or_else(err)?;
    let x: f64 = x.trim().parse().map_err(|_| err())?;
    let y: f64 = y.trim().parse().map_err(|_| err())?;
    if x.is_finite() && y.is_finite() {
        Ok((x, y))
    } else {
        Err(err())
    }
}

/// The planned cell for a map-frame position, by the library's rule
/// ([`boustro::robot::pose_cell`]: the cell holding it if the robot may be there, else
/// the nearest such cell within one tool width), outside the keep-out and, with
/// `--stay-inside`, inside the region; the error names `flag` and `place`.
pub fn pose_cell(
    p: &Prepared,
    zones: &Zones,
    x: f64,
    y: f64,
    flag: &str,
    place: &str,
) -> Result<Cell> {
    let rules = zones.rules(None);
    p.pose_cell(|i| rules.allows(i), x, y).map_err(|e| match e {
        PoseError::NoFrame => anyhow!(
            "{place}: {flag} needs map coordinates, but this {} map has no resolution (expected a map with a frame: give --resolution METERS, or a cell with --start/--end)",
            p.fine.format.name()
        ),
        e => anyhow!("{place}: {flag} {e}"),
    })
}
