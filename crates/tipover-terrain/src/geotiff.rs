//! GeoTIFF elevation models, through the `tiff` crate: one band of
//! float32, float64 or 16/32-bit integers (8-bit too), in strips or tiles,
//! uncompressed, LZW, Deflate or PackBits (with or without a predictor);
//! georeferencing from ModelPixelScale + ModelTiepoint or a
//! ModelTransformation without rotation; the CRS's kind and units from the
//! GeoKeyDirectory; nodata from GDAL's GDAL_NODATA tag.
//!
//! The image is decoded one strip or tile at a time straight into the
//! heights, so memory is the heights plus one chunk.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use tiff::decoder::{ChunkType, Decoder, DecodingResult, Limits};
use tiff::tags::Tag;

use crate::dem::{check_size, Crs, Dem, DemBuilder, DemError, GeoKeys, Georef, MAX_CELLS};

/// GeoTIFF tags (GeoTIFF 1.1, OGC 19-008r4, section 7).
const GEO_DOUBLE_PARAMS: u16 = 34736;
const GEO_ASCII_PARAMS: u16 = 34737;
/// GeoKeys used (OGC 19-008r4, annex B).
const GT_MODEL_TYPE: u16 = 1024;
const GT_RASTER_TYPE: u16 = 1025;
const GEOGRAPHIC_TYPE: u16 = 2048;
const GEOG_ANGULAR_UNITS: u16 = 2054;
const PROJECTED_CS_TYPE: u16 = 3072;
const PROJ_LINEAR_UNITS: u16 = 3076;
const VERTICAL_UNITS: u16 = 4099;
/// Model types.
const MODEL_PROJECTED: u16 = 1;
const MODEL_GEOGRAPHIC: u16 = 2;
/// Raster type: pixel is point (the tiepoint is a cell centre).
const RASTER_PIXEL_IS_POINT: u16 = 2;
/// EPSG units.
const UNIT_METRE: u16 = 9001;
const UNIT_FOOT: u16 = 9002;
const UNIT_US_SURVEY_FOOT: u16 = 9003;
const UNIT_DEGREE: u16 = 9102;
/// A key whose value is "user-defined" or not given.
const USER_DEFINED: u16 = 32767;

/// Largest strip or tile decoded at once, bytes.
const MAX_CHUNK_BYTES: usize = 256 << 20;
/// Largest tag value read (tile offsets of a large tiled raster), bytes.
const MAX_TAG_BYTES: usize = 64 << 20;

/// Options of the readers.
#[derive(Clone, Copy, Debug)]
pub struct ReadOptions {
    /// Largest raster, cells.
    pub max_cells: u64,
}

impl ReadOptions {
    /// The default limits ([`MAX_CELLS`]).
    pub const DEFAULT: ReadOptions = ReadOptions {
        max_cells: MAX_CELLS,
    };
}

/// Read a GeoTIFF elevation model.
pub fn read(path: &Path, options: ReadOptions) -> Result<Dem, DemError> {
    let name = path.display().to_string();
    let io = |source| DemError::Io {
        file: name.clone(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(DemError::format(
            &name,
            "not a regular file (a folder, device or pipe)",
        ));
    }
    let file = File::open(path).map_err(io)?;
    let mut limits = Limits::default();
    limits.decoding_buffer_size = MAX_CHUNK_BYTES;
    limits.ifd_value_size = MAX_TAG_BYTES;
    limits.intermediate_buffer_size = MAX_CHUNK_BYTES;
    let tiff_err = |what: &str, e: tiff::TiffError| {
        DemError::format(&name, format!("{what}: {e} (is it a TIFF file?)"))
    };
    let mut d = Decoder::new(BufReader::new(file))
        .map_err(|e| tiff_err("not a readable TIFF", e))?
        .with_limits(limits);
    let (w, h) = d.dimensions().map_err(|e| tiff_err("no image size", e))?;
    check_size(&name, w as u64, h as u64, options.max_cells)?;
    let samples: u64 = d
        .find_tag_unsigned(Tag::SamplesPerPixel)
        .map_err(|e| tiff_err("SamplesPerPixel", e))?
        .unwrap_or(1);
    if samples != 1 {
        return Err(DemError::format(
            &name,
            format!("it has {samples} bands (samples per pixel); an elevation model has one (gdal_translate -b 1 picks the first)"),
        ));
    }
    let compression: u16 = d
        .find_tag_unsigned(Tag::Compression)
        .map_err(|e| tiff_err("Compression", e))?
        .unwrap_or(1);
    match compression {
        1 | 5 | 8 | 32946 | 32773 => {}
        c => {
            return Err(DemError::format(
                &name,
                format!(
                    "unsupported compression {} (code {c}); supported: none, LZW, Deflate, PackBits (gdal_translate -co COMPRESS=DEFLATE rewrites it)",
                    compression_name(c)
                ),
            ))
        }
    }
    let format: u16 = d
        .find_tag_unsigned_vec::<u16>(Tag::SampleFormat)
        .map_err(|e| tiff_err("SampleFormat", e))?
        .and_then(|v| v.first().copied())
        .unwrap_or(1);
    let bits: u16 = d
        .find_tag_unsigned_vec::<u16>(Tag::BitsPerSample)
        .map_err(|e| tiff_err("BitsPerSample", e))?
        .and_then(|v| v.first().copied())
        .unwrap_or(1);
    match (format, bits) {
        (3, 32) | (3, 64) | (2, 16) | (2, 32) | (1, 8) | (1, 16) | (1, 32) => {}
        _ => {
            return Err(DemError::format(
                &name,
                format!("unsupported sample type ({bits}-bit, sample format {format}); supported: float32, float64, int16, int32, uint8, uint16, uint32"),
            ))
        }
    }

    // Georeferencing.
    let doubles =
        |d: &mut Decoder<BufReader<File>>, tag: Tag| -> Result<Option<Vec<f64>>, DemError> {
            match d.find_tag(tag) {
                Ok(Some(v)) => v
                    .into_f64_vec()
                    .map(Some)
                    .map_err(|e| tiff_err("a georeferencing tag", e)),
                Ok(None) => Ok(None),
                Err(e) => Err(tiff_err("a georeferencing tag", e)),
            }
        };
    let scale = doubles(&mut d, Tag::ModelPixelScaleTag)?;
    let tie = doubles(&mut d, Tag::ModelTiepointTag)?;
    let transform = doubles(&mut d, Tag::ModelTransformationTag)?;
    let directory: Option<Vec<u16>> = d
        .find_tag_unsigned_vec(Tag::GeoKeyDirectoryTag)
        .map_err(|e| tiff_err("GeoKeyDirectory", e))?;
    let geo_doubles = doubles(&mut d, Tag::Unknown(GEO_DOUBLE_PARAMS))?.unwrap_or_default();
    let geo_ascii = match d.find_tag(Tag::Unknown(GEO_ASCII_PARAMS)) {
        Ok(Some(v)) => v.into_string().unwrap_or_default(),
        _ => String::new(),
    };
    let Some(directory) = directory else {
        return Err(DemError::format(
            &name,
            "missing georeferencing: no GeoKeyDirectory, so the CRS (metres or degrees) is unknown; assign one with gdal_edit.py -a_srs EPSG:...",
        ));
    };
    let keys = parse_keys(&name, &directory)?;
    let key = |id: u16| keys.iter().find(|k| k.0 == id).map(|k| k.1);
    let pixel_is_point = key(GT_RASTER_TYPE) == Some(RASTER_PIXEL_IS_POINT);
    let crs = match key(GT_MODEL_TYPE) {
        Some(MODEL_PROJECTED) => {
            let unit_m = match key(PROJ_LINEAR_UNITS) {
                None | Some(UNIT_METRE) => 1.0,
                Some(UNIT_FOOT) => 0.3048,
                Some(UNIT_US_SURVEY_FOOT) => 1200.0 / 3937.0,
                Some(USER_DEFINED) if key(PROJECTED_CS_TYPE).is_some_and(|c| c != USER_DEFINED) => 1.0,
                Some(u) => {
                    return Err(DemError::format(
                        &name,
                        format!("unsupported linear unit EPSG:{u} of the projected CRS; supported: metre (9001), foot (9002), US survey foot (9003)"),
                    ))
                }
            };
            Crs::Projected {
                epsg: key(PROJECTED_CS_TYPE)
                    .filter(|c| *c != USER_DEFINED)
                    .map(u32::from),
                unit_m,
            }
        }
        Some(MODEL_GEOGRAPHIC) => {
            match key(GEOG_ANGULAR_UNITS) {
                None | Some(UNIT_DEGREE) => {}
                Some(u) => {
                    return Err(DemError::format(
                        &name,
                        format!("unsupported angular unit EPSG:{u} of the geographic CRS; supported: degree (9102)"),
                    ))
                }
            }
            Crs::Geographic {
                epsg: key(GEOGRAPHIC_TYPE)
                    .filter(|c| *c != USER_DEFINED)
                    .map(u32::from),
            }
        }
        Some(m) => {
            return Err(DemError::format(
                &name,
                format!("unsupported model type {m} (GTModelTypeGeoKey); supported: projected (1) and geographic (2)"),
            ))
        }
        None => {
            return Err(DemError::format(
                &name,
                "missing georeferencing: the GeoKeyDirectory has no model type (projected or geographic)",
            ))
        }
    };
    let z_unit_m = match key(VERTICAL_UNITS) {
        None | Some(UNIT_METRE) | Some(USER_DEFINED) => 1.0,
        Some(UNIT_FOOT) => 0.3048,
        Some(UNIT_US_SURVEY_FOOT) => 1200.0 / 3937.0,
        Some(u) => {
            return Err(DemError::format(
                &name,
                format!(
                    "unsupported vertical unit EPSG:{u}; supported: metre, foot, US survey foot"
                ),
            ))
        }
    };
    // Corner or centre of cell (0, 0) and the steps.
    let (x, y, dx, dy) = match (scale, tie, transform) {
        (Some(s), Some(t), _) if s.len() >= 2 && t.len() >= 6 => {
            // Tiepoint (i, j) -> (x, y): the cell corner at raster (i, j).
            let (sx, sy) = (s[0], s[1]);
            (t[3] - t[0] * sx, t[4] + t[1] * sy, sx, -sy)
        }
        (_, _, Some(m)) if m.len() == 16 => {
            if m[1] != 0.0 || m[4] != 0.0 {
                return Err(DemError::format(
                    &name,
                    "the ModelTransformation rotates or shears the raster; only north-up rasters are supported (gdalwarp resamples one)",
                ));
            }
            (m[3], m[7], m[0], m[5])
        }
        _ => {
            return Err(DemError::format(
                &name,
                "missing georeferencing: neither ModelPixelScale with ModelTiepoint nor ModelTransformation",
            ))
        }
    };
    if !(x.is_finite()
        && y.is_finite()
        && dx.is_finite()
        && dy.is_finite()
        && dx != 0.0
        && dy != 0.0)
    {
        return Err(DemError::format(
            &name,
            format!("bad georeferencing: origin ({x}, {y}), cell ({dx}, {dy}) must be finite, the cell non-zero"),
        ));
    }
    // With PixelIsArea the tiepoint is the corner of cell (0, 0); its centre
    // is half a cell in. With PixelIsPoint it is the centre itself.
    let (x0, y0) = if pixel_is_point {
        (x, y)
    } else {
        (x + 0.5 * dx, y + 0.5 * dy)
    };
    if let Crs::Geographic { .. } = crs {
        let y_end = y0 + (h as f64 - 1.0) * dy;
        if !(y0.abs() <= 90.0 && y_end.abs() <= 90.0) {
            return Err(DemError::format(
                &name,
                format!("geographic raster with latitudes {y0} to {y_end} beyond +-90 degrees"),
            ));
        }
    }
    let georef = Georef {
        x0,
        y0,
        dx,
        dy,
        crs,
        geokeys: Some(GeoKeys {
            directory,
            doubles: geo_doubles,
            ascii: geo_ascii,
        }),
    };
    let nodata = match d.find_tag(Tag::GdalNodata) {
        Ok(Some(v)) => {
            let s = v.into_string().unwrap_or_default();
            let s = s.trim_matches(|c: char| c == '\0' || c.is_whitespace());
            Some(s.parse::<f64>().map_err(|_| {
                DemError::format(&name, format!("GDAL_NODATA value {s:?} is not a number"))
            })?)
        }
        _ => None,
    };

    // The cells, a chunk at a time.
    let (w, h) = (w as usize, h as usize);
    let mut b = DemBuilder::new(w, h, z_unit_m);
    let chunks = match d.get_chunk_type() {
        ChunkType::Strip => d.strip_count(),
        ChunkType::Tile => d.tile_count(),
    }
    .map_err(|e| tiff_err("chunk count", e))?;
    let (cw, ch) = d.chunk_dimensions();
    let (cw, ch) = (cw as usize, ch as usize);
    let across = w.div_ceil(cw.max(1)).max(1);
    // The nodata value is a marker: equal as stored, not nearly.
    #[allow(clippy::float_cmp)]
    let is_nodata = |v: f64| match nodata {
        Some(n) if n.is_nan() => v.is_nan(),
        Some(n) => v == n,
        None => false,
    };
    for k in 0..chunks {
        let (dw, dh) = d.chunk_data_dimensions(k);
        let (dw, dh) = (dw as usize, dh as usize);
        let (c0, r0) = match d.get_chunk_type() {
            ChunkType::Strip => (0, k as usize * ch),
            ChunkType::Tile => ((k as usize % across) * cw, (k as usize / across) * ch),
        };
        let data = d
            .read_chunk(k)
            .map_err(|e| tiff_err(&format!("cannot decode chunk {k}"), e))?;
        let mut put = |idx: usize, v: f64| {
            let (c, r) = (c0 + idx % dw, r0 + idx / dw);
            if c < w && r < h {
                b.set(c, r, (!is_nodata(v)).then_some(v));
            }
        };
        let expect = dw * dh;
        macro_rules! fill {
            ($v:expr) => {{
                if $v.len() < expect {
                    return Err(DemError::format(
                        &name,
                        format!("chunk {k} is short: {} of {expect} cells", $v.len()),
                    ));
                }
                for (i, x) in $v.iter().take(expect).enumerate() {
                    put(i, *x as f64);
                }
            }};
        }
        match data {
            DecodingResult::F32(v) => fill!(v),
            DecodingResult::F64(v) => fill!(v),
            DecodingResult::I16(v) => fill!(v),
            DecodingResult::I32(v) => fill!(v),
            DecodingResult::U8(v) => fill!(v),
            DecodingResult::U16(v) => fill!(v),
            DecodingResult::U32(v) => fill!(v),
            _ => {
                return Err(DemError::format(
                    &name,
                    "unsupported sample type in the image data",
                ))
            }
        }
    }
    b.finish(&name, georef, nodata)
}

/// The (key, inline value) pairs of a GeoKeyDirectory; keys stored in other
/// tags are skipped (tipover needs only inline ones).
fn parse_keys(name: &str, dir: &[u16]) -> Result<Vec<(u16, u16)>, DemError> {
    if dir.len() < 4 || dir[0] != 1 {
        return Err(DemError::format(
            name,
            "the GeoKeyDirectory is malformed (header)",
        ));
    }
    let n = dir[3] as usize;
    if dir.len() < 4 + 4 * n {
        return Err(DemError::format(
            name,
            format!(
                "the GeoKeyDirectory announces {n} keys but holds {}",
                (dir.len() - 4) / 4
            ),
        ));
    }
    Ok((0..n)
        .filter_map(|k| {
            let e = &dir[4 + 4 * k..8 + 4 * k];
            (e[1] == 0).then_some((e[0], e[3]))
        })
        .collect())
}

fn compression_name(code: u16) -> &'static str {
    match code {
        2 => "CCITT RLE",
        3 | 4 => "CCITT fax",
        6 | 7 => "JPEG",
        34887 => "LERC",
        34925 => "LZMA",
        50000 => "ZSTD",
        50001 => "WebP",
        _ => "unknown",
    }
}
