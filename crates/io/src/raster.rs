//! Decoding PNG and PGM images into pixels, with the size checked before decoding.

use crate::LoadError;
use image::{DynamicImage, ImageFormat, ImageReader, Limits};
use std::io::Cursor;
use std::path::Path;

/// A decoded image: one colour value per pixel (grey) or three (RGB), and alpha if the
/// image has an alpha channel. Row 0 is the top row.
#[derive(Clone, Debug)]
pub(crate) struct Raster {
    pub width: u32,
    pub height: u32,
    /// Colour channels per pixel: 1 (grey) or 3 (RGB).
    pub channels: usize,
    pub has_alpha: bool,
    /// `channels` values then, if `has_alpha`, one alpha value, per pixel, row-major.
    pub data: Vec<u8>,
}

impl Raster {
    fn stride(&self) -> usize {
        self.channels + usize::from(self.has_alpha)
    }

    /// The pixels in row-major order: colour channels and alpha.
    pub fn pixels(&self) -> impl Iterator<Item = (&[u8], Option<u8>)> + '_ {
        let stride = self.stride();
        self.data.chunks_exact(stride).map(move |px| {
            let (colour, rest) = px.split_at(self.channels);
            (colour, rest.first().copied())
        })
    }
}

fn image_err(path: &Path, message: impl Into<String>) -> LoadError {
    LoadError::Image {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// Read and decode a PNG or PNM (PGM, PPM, PBM, PAM) image file, refusing one of more
/// than `max_cells` pixels before decoding it.
pub(crate) fn read_raster(path: &Path, max_cells: u64) -> Result<Raster, LoadError> {
    let bytes = std::fs::read(path).map_err(|source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    decode_raster(&bytes, path, max_cells)
}

/// Decode image bytes; `path` names them in errors.
pub(crate) fn decode_raster(
    bytes: &[u8],
    path: &Path,
    max_cells: u64,
) -> Result<Raster, LoadError> {
    if bytes.is_empty() {
        return Err(image_err(path, "empty file (expected a PNG or PGM image)"));
    }
    let reader = || -> Result<ImageReader<Cursor<&[u8]>>, LoadError> {
        let r = ImageReader::new(Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| image_err(path, format!("cannot read the image: {e}")))?;
        match r.format() {
            Some(ImageFormat::Png | ImageFormat::Pnm) => Ok(r),
            Some(other) => Err(image_err(
                path,
                format!("{other:?} images are not supported (expected a PNG or PGM image)"),
            )),
            None => Err(image_err(
                path,
                "not a PNG or PGM image (expected a PNG signature or a P1-P6 netpbm header)",
            )),
        }
    };
    // no decoder limits for the header: the cell limit below is the one that decides
    let mut header = reader()?;
    header.no_limits();
    let (width, height) = header
        .into_dimensions()
        .map_err(|e| {
            image_err(
                path,
                format!(
                    "bad image header: {} (expected a PNG header or a netpbm header: magic, width, height, maxval)",
                    one_line(&e)
                ),
            )
        })?;
    let cells = width as u64 * height as u64;
    if cells > max_cells {
        return Err(LoadError::TooLarge {
            path: path.to_path_buf(),
            rows: height as u64,
            cols: width as u64,
            limit: max_cells,
        });
    }
    if cells == 0 {
        return Err(image_err(
            path,
            "the image has no pixels (expected width and height of at least 1)",
        ));
    }
    let format = reader()?.format();
    if format == Some(ImageFormat::Pnm) {
        check_pnm_size(bytes, width, height, path)?;
    }
    // The decoder allocates the whole pixel buffer before reading a pixel, and aborts the
    // process if that fails: ask for the memory first, so a header that claims more than
    // the machine has is an error.
    let most_bytes = usize::try_from(cells.saturating_mul(8)).unwrap_or(usize::MAX);
    if Vec::<u8>::new().try_reserve_exact(most_bytes).is_err() {
        return Err(image_err(
            path,
            format!(
                "cannot allocate memory for {width} x {height} pixels (expected an image that fits in memory; lower the cell limit)"
            ),
        ));
    }
    let mut r = reader()?;
    let mut limits = Limits::default();
    limits.max_image_width = Some(width);
    limits.max_image_height = Some(height);
    // 8 bytes per pixel covers 16-bit RGBA; with the cell limit this bounds memory
    limits.max_alloc = Some(cells.saturating_mul(8).saturating_add(1 << 20));
    r.limits(limits);
    let img = r.decode().map_err(|e| {
        image_err(
            path,
            format!(
                "cannot decode the image ({width} x {height} pixels): {} (expected complete pixel data; is the file truncated or corrupt?)",
                one_line(&e)
            ),
        )
    })?;
    let has_alpha = img.color().has_alpha();
    let (channels, data) = match (img.color().has_color(), has_alpha) {
        (false, false) => (1, img.into_luma8().into_raw()),
        (false, true) => (1, img.into_luma_alpha8().into_raw()),
        (true, false) => (3, img.into_rgb8().into_raw()),
        (true, true) => (3, DynamicImage::into_rgba8(img).into_raw()),
    };
    Ok(Raster {
        width,
        height,
        channels,
        has_alpha,
        data,
    })
}

/// Netpbm checks the decoder does not make: its size arithmetic is 32-bit (it overflows
/// past 2^32 bytes of samples), and a file shorter than its pixels is truncated. Every
/// pixel takes at least one byte (one ASCII digit, or one binary sample), except in the
/// binary bitmap P4, which packs a row into `ceil(width / 8)` bytes.
fn check_pnm_size(bytes: &[u8], width: u32, height: u32, path: &Path) -> Result<(), LoadError> {
    let pixels = width as u64 * height as u64;
    // up to 4 samples (PAM RGBA) of up to 2 bytes each
    if pixels.saturating_mul(8) > u32::MAX as u64 {
        return Err(image_err(
            path,
            format!(
                "{width} x {height} pixels is too large for a netpbm image (expected at most {} pixels)",
                u32::MAX / 8
            ),
        ));
    }
    let least = if bytes.get(..2) == Some(b"P4") {
        (width as u64).div_ceil(8) * height as u64
    } else {
        pixels
    };
    if (bytes.len() as u64) < least {
        return Err(image_err(
            path,
            format!(
                "cannot decode the image ({width} x {height} pixels): the file has {} bytes (expected at least {least} bytes of pixel data; is it truncated?)",
                bytes.len()
            ),
        ));
    }
    Ok(())
}

fn one_line(e: &dyn std::fmt::Display) -> String {
    e.to_string().replace('\n', " ")
}
