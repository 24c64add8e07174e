//! GeoTIFF elevation models, through the `tiff` crate: one band of
//! float32, float64 or 16/32-bit integers (8-bit too), in strips or tiles,
//! uncompressed, LZW, Deflate or PackBits (with or without a predictor);
//! georeferencing from ModelPixelScale + ModelTiepoint or a
//! ModelTransformation without rotation; the CRS's kind and units from the
//! GeoKeyDirectory; nodata from GDAL's GDAL_NODATA tag.
//!
//! The image is decoded one strip or tile at a time straight into the
//! heights, so memory is the heights plus one chunk; the heights are
//! taken only once the header is known to fit the file (no compression
//! packs more than `max_expansion` bytes into one). The first directory
//! is checked before the `tiff` crate reads it, and a panic of the crate
//! is caught where the file is read: a damaged file is an error.

use std::io::{BufReader, Read, Seek, SeekFrom};
use std::panic::AssertUnwindSafe;
use std::path::Path;

use tiff::decoder::{ChunkType, Decoder, DecodingResult, Limits};
use tiff::tags::Tag;

use crate::dem::{
    check_file_holds, check_size, Crs, Dem, DemBuilder, DemError, GeoKeys, Georef, MAX_CELLS,
};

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
    let f = crate::dem::open(path)?;
    read_from(&f.name, BufReader::new(f.file), f.len, options)
}

/// Read a GeoTIFF elevation model of `len` bytes from `reader`, named
/// `name` in errors. Its first directory is checked before the decoder
/// sees it (`check_directory`); and should the decoder panic all the
/// same on some other damage, that is caught here and is an error too:
/// no file makes the program die.
pub fn read_from<R: Read + Seek>(
    name: &str,
    mut reader: R,
    len: u64,
    options: ReadOptions,
) -> Result<Dem, DemError> {
    check_directory(name, &mut reader)?;
    reader
        .seek(SeekFrom::Start(0))
        .map_err(|source| DemError::Io {
            file: name.to_string(),
            source,
        })?;
    match std::panic::catch_unwind(AssertUnwindSafe(|| decode(name, reader, len, options))) {
        Ok(result) => result,
        Err(payload) => {
            let why = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            Err(DemError::format(
                name,
                format!("the TIFF decoder failed on it ({why}): the file is damaged"),
            ))
        }
    }
}

/// Field types of a TIFF entry (TIFF 6.0, section 2; BigTIFF's 16 to 18).
const INTEGER_TYPES: &[u16] = &[1, 3, 4, 16];
const REAL_TYPES: &[u16] = &[11, 12];
const ASCII_TYPE: &[u16] = &[2];
const ANY_TYPE: &[u16] = &[1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 16, 17, 18];

/// Tags that the `tiff` crate's decoder or this reader read values of,
/// with the field types their values may have: none may have a count of
/// 0, nor a type the decoder would turn into no values (it takes the
/// first value of some without looking: SampleFormat with a count of 0,
/// or as an ASCII string of NULs, panicked in tiff 0.10.3).
const READ_TAGS: [(u16, &str, &[u16]); 24] = [
    (256, "ImageWidth", INTEGER_TYPES),
    (257, "ImageLength", INTEGER_TYPES),
    (258, "BitsPerSample", INTEGER_TYPES),
    (259, "Compression", INTEGER_TYPES),
    (262, "PhotometricInterpretation", INTEGER_TYPES),
    (273, "StripOffsets", INTEGER_TYPES),
    (277, "SamplesPerPixel", INTEGER_TYPES),
    (278, "RowsPerStrip", INTEGER_TYPES),
    (279, "StripByteCounts", INTEGER_TYPES),
    (284, "PlanarConfiguration", INTEGER_TYPES),
    (317, "Predictor", INTEGER_TYPES),
    (322, "TileWidth", INTEGER_TYPES),
    (323, "TileLength", INTEGER_TYPES),
    (324, "TileOffsets", INTEGER_TYPES),
    (325, "TileByteCounts", INTEGER_TYPES),
    (338, "ExtraSamples", INTEGER_TYPES),
    (339, "SampleFormat", INTEGER_TYPES),
    (347, "JPEGTables", ANY_TYPE),
    (33550, "ModelPixelScale", REAL_TYPES),
    (33922, "ModelTiepoint", REAL_TYPES),
    (34264, "ModelTransformation", REAL_TYPES),
    (34735, "GeoKeyDirectory", INTEGER_TYPES),
    (GEO_DOUBLE_PARAMS, "GeoDoubleParams", REAL_TYPES),
    (42113, "GDAL_NODATA", ASCII_TYPE),
];

/// Most entries in a directory read (a GeoTIFF has some twenty).
const MAX_ENTRIES: u64 = 4096;

/// Check the first image file directory (classic TIFF or BigTIFF) before
/// the decoder reads it: at most [`MAX_ENTRIES`] entries, every tag whose
/// values are read has at least one, of a type that holds what it means
/// (numbers, or GDAL_NODATA's text), and a BigTIFF entry is of a known
/// type (the decoder would read the entries after one out of step, and
/// panic on what it then finds). What this check cannot read (a header that is not a TIFF's, a
/// directory past the end) it leaves to the decoder, which says so.
fn check_directory<R: Read + Seek>(name: &str, r: &mut R) -> Result<(), DemError> {
    let mut head = [0u8; 16];
    if r.read_exact(&mut head).is_err() {
        return Ok(());
    }
    let le = match &head[..2] {
        b"II" => true,
        b"MM" => false,
        _ => return Ok(()),
    };
    let u16_of = |b: &[u8]| {
        let a = [b[0], b[1]];
        if le {
            u16::from_le_bytes(a)
        } else {
            u16::from_be_bytes(a)
        }
    };
    let u32_of = |b: &[u8]| {
        let a = [b[0], b[1], b[2], b[3]];
        if le {
            u32::from_le_bytes(a)
        } else {
            u32::from_be_bytes(a)
        }
    };
    let u64_of = |b: &[u8]| {
        let a: [u8; 8] = b[..8].try_into().unwrap_or_default();
        if le {
            u64::from_le_bytes(a)
        } else {
            u64::from_be_bytes(a)
        }
    };
    let big = match u16_of(&head[2..4]) {
        42 => false,
        43 => true,
        _ => return Ok(()),
    };
    let ifd = if big {
        u64_of(&head[8..16])
    } else {
        u32_of(&head[4..8]) as u64
    };
    if r.seek(SeekFrom::Start(ifd)).is_err() {
        return Ok(());
    }
    let mut n = [0u8; 8];
    let count_bytes = if big { 8 } else { 2 };
    if r.read_exact(&mut n[..count_bytes]).is_err() {
        return Ok(());
    }
    let entries = if big { u64_of(&n) } else { u16_of(&n) as u64 };
    if entries > MAX_ENTRIES {
        return Err(DemError::format(
            name,
            format!("the TIFF directory announces {entries} entries, more than {MAX_ENTRIES}: the file is damaged"),
        ));
    }
    let entry_bytes = if big { 20 } else { 12 };
    let mut e = [0u8; 20];
    for _ in 0..entries {
        if r.read_exact(&mut e[..entry_bytes]).is_err() {
            return Ok(());
        }
        let tag = u16_of(&e[..2]);
        // tiff 0.10.3 skips an entry of an unknown type by 8 bytes, right
        // for a classic TIFF's 12-byte entries but not for BigTIFF's 20:
        // every entry after it would be read out of step.
        let typ = u16_of(&e[2..4]);
        if big && !ANY_TYPE.contains(&typ) {
            return Err(DemError::format(
                name,
                format!(
                    "the BigTIFF tag {tag} has an unknown field type {typ}: the file is damaged"
                ),
            ));
        }
        let count = if big {
            u64_of(&e[4..12])
        } else {
            u32_of(&e[4..8]) as u64
        };
        if let Some((_, tag_name, types)) = READ_TAGS.iter().find(|(t, _, _)| *t == tag) {
            if count == 0 {
                return Err(DemError::format(
                    name,
                    format!("the TIFF tag {tag_name} ({tag}) has no value (a count of 0): the file is damaged"),
                ));
            }
            if !types.contains(&typ) {
                return Err(DemError::format(
                    name,
                    format!("the TIFF tag {tag_name} ({tag}) has values of field type {typ}, not one of {types:?}: the file is damaged"),
                ));
            }
        }
    }
    Ok(())
}

/// The most bytes of image data a compressed byte can decode to: no file
/// holds more cells than its length times this. None: 1; PackBits: 64 (2
/// bytes for a run of 128); Deflate: 1032 (its densest stream, 258 bytes
/// a 2-bit code, with block overheads); LZW: 2731 (a 12-bit code is at
/// most a string of the table's 4096 entries).
fn max_expansion(compression: u16) -> u64 {
    match compression {
        32773 => 64,
        8 | 32946 => 1032,
        5 => 2731,
        _ => 1,
    }
}

type Tiff<R> = Decoder<R>;

fn tiff_err(name: &str, what: &str, e: tiff::TiffError) -> DemError {
    DemError::format(name, format!("{what}: {e} (is it a TIFF file?)"))
}

/// The decoding proper, behind `read_from`'s checks.
fn decode<R: Read + Seek>(
    name: &str,
    reader: R,
    len: u64,
    options: ReadOptions,
) -> Result<Dem, DemError> {
    let mut limits = Limits::default();
    limits.decoding_buffer_size = MAX_CHUNK_BYTES;
    limits.ifd_value_size = MAX_TAG_BYTES;
    limits.intermediate_buffer_size = MAX_CHUNK_BYTES;
    let mut d = Decoder::new(reader)
        .map_err(|e| tiff_err(name, "not a readable TIFF", e))?
        .with_limits(limits);
    let (w, h) = d
        .dimensions()
        .map_err(|e| tiff_err(name, "no image size", e))?;
    check_size(name, w as u64, h as u64, options.max_cells)?;
    let (compression, bits) = sample_type(name, &mut d)?;
    let needed = (w as u64) * (h as u64) * u64::from(bits / 8);
    let ratio = max_expansion(compression);
    check_file_holds(
        name,
        w as u64,
        h as u64,
        needed.div_ceil(ratio),
        len,
        &format!("{bits}-bit samples, compressed at most {ratio} to 1"),
    )?;
    let (georef, z_unit_m) = georef_of(name, &mut d)?;
    georef.check(name, w as usize, h as usize)?;
    let nodata = match d.find_tag(Tag::GdalNodata) {
        Ok(Some(v)) => {
            let s = v.into_string().unwrap_or_default();
            let s = s.trim_matches(|c: char| c == '\0' || c.is_whitespace());
            Some(s.parse::<f64>().map_err(|_| {
                DemError::format(name, format!("GDAL_NODATA value {s:?} is not a number"))
            })?)
        }
        _ => None,
    };
    let mut b = DemBuilder::new(w as usize, h as usize, z_unit_m);
    read_cells(name, &mut d, &mut b, nodata)?;
    b.finish(name, georef, nodata)
}

/// One band of a supported compression and sample type: (compression,
/// bits per sample).
fn sample_type<R: Read + Seek>(name: &str, d: &mut Tiff<R>) -> Result<(u16, u16), DemError> {
    let samples: u64 = d
        .find_tag_unsigned(Tag::SamplesPerPixel)
        .map_err(|e| tiff_err(name, "SamplesPerPixel", e))?
        .unwrap_or(1);
    if samples != 1 {
        return Err(DemError::format(
            name,
            format!("it has {samples} bands (samples per pixel); an elevation model has one (gdal_translate -b 1 picks the first)"),
        ));
    }
    let compression: u16 = d
        .find_tag_unsigned(Tag::Compression)
        .map_err(|e| tiff_err(name, "Compression", e))?
        .unwrap_or(1);
    match compression {
        1 | 5 | 8 | 32946 | 32773 => {}
        c => {
            return Err(DemError::format(
                name,
                format!(
                    "unsupported compression {} (code {c}); supported: none, LZW, Deflate, PackBits (gdal_translate -co COMPRESS=DEFLATE rewrites it)",
                    compression_name(c)
                ),
            ))
        }
    }
    let first = |d: &mut Tiff<R>, tag: Tag, what: &str| -> Result<u16, DemError> {
        Ok(d.find_tag_unsigned_vec::<u16>(tag)
            .map_err(|e| tiff_err(name, what, e))?
            .and_then(|v| v.first().copied())
            .unwrap_or(1))
    };
    let format = first(d, Tag::SampleFormat, "SampleFormat")?;
    let bits = first(d, Tag::BitsPerSample, "BitsPerSample")?;
    match (format, bits) {
        (3, 32) | (3, 64) | (2, 16) | (2, 32) | (1, 8) | (1, 16) | (1, 32) => Ok((compression, bits)),
        _ => Err(DemError::format(
            name,
            format!("unsupported sample type ({bits}-bit, sample format {format}); supported: float32, float64, int16, int32, uint8, uint16, uint32"),
        )),
    }
}

/// The georeferencing (not yet checked: [`Georef::check`]) and the
/// heights' unit in metres, from the GeoTIFF tags.
fn georef_of<R: Read + Seek>(name: &str, d: &mut Tiff<R>) -> Result<(Georef, f64), DemError> {
    let doubles = |d: &mut Tiff<R>, tag: Tag| -> Result<Option<Vec<f64>>, DemError> {
        match d.find_tag(tag) {
            Ok(Some(v)) => v
                .into_f64_vec()
                .map(Some)
                .map_err(|e| tiff_err(name, "a georeferencing tag", e)),
            Ok(None) => Ok(None),
            Err(e) => Err(tiff_err(name, "a georeferencing tag", e)),
        }
    };
    let scale = doubles(d, Tag::ModelPixelScaleTag)?;
    let tie = doubles(d, Tag::ModelTiepointTag)?;
    let transform = doubles(d, Tag::ModelTransformationTag)?;
    let directory: Option<Vec<u16>> = d
        .find_tag_unsigned_vec(Tag::GeoKeyDirectoryTag)
        .map_err(|e| tiff_err(name, "GeoKeyDirectory", e))?;
    let geo_doubles = doubles(d, Tag::Unknown(GEO_DOUBLE_PARAMS))?.unwrap_or_default();
    let geo_ascii = match d.find_tag(Tag::Unknown(GEO_ASCII_PARAMS)) {
        Ok(Some(v)) => v.into_string().unwrap_or_default(),
        _ => String::new(),
    };
    let Some(directory) = directory else {
        return Err(DemError::format(
            name,
            "missing georeferencing: no GeoKeyDirectory, so the CRS (metres or degrees) is unknown; assign one with gdal_edit.py -a_srs EPSG:...",
        ));
    };
    let keys = parse_keys(name, &directory)?;
    let key = |id: u16| keys.iter().find(|k| k.0 == id).map(|k| k.1);
    let pixel_is_point = key(GT_RASTER_TYPE) == Some(RASTER_PIXEL_IS_POINT);
    let crs = crs_of(name, &key)?;
    let z_unit_m = match key(VERTICAL_UNITS) {
        None | Some(UNIT_METRE) | Some(USER_DEFINED) => 1.0,
        Some(UNIT_FOOT) => 0.3048,
        Some(UNIT_US_SURVEY_FOOT) => 1200.0 / 3937.0,
        Some(u) => {
            return Err(DemError::format(
                name,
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
                    name,
                    "the ModelTransformation rotates or shears the raster; only north-up rasters are supported (gdalwarp resamples one)",
                ));
            }
            (m[3], m[7], m[0], m[5])
        }
        _ => {
            return Err(DemError::format(
                name,
                "missing georeferencing: neither ModelPixelScale with ModelTiepoint nor ModelTransformation",
            ))
        }
    };
    // With PixelIsArea the tiepoint is the corner of cell (0, 0); its centre
    // is half a cell in. With PixelIsPoint it is the centre itself.
    let (x0, y0) = if pixel_is_point {
        (x, y)
    } else {
        (x + 0.5 * dx, y + 0.5 * dy)
    };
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
    Ok((georef, z_unit_m))
}

/// The CRS's kind and units from the GeoKeys.
fn crs_of(name: &str, key: &dyn Fn(u16) -> Option<u16>) -> Result<Crs, DemError> {
    match key(GT_MODEL_TYPE) {
        Some(MODEL_PROJECTED) => {
            let unit_m = match key(PROJ_LINEAR_UNITS) {
                None | Some(UNIT_METRE) => 1.0,
                Some(UNIT_FOOT) => 0.3048,
                Some(UNIT_US_SURVEY_FOOT) => 1200.0 / 3937.0,
                Some(USER_DEFINED) if key(PROJECTED_CS_TYPE).is_some_and(|c| c != USER_DEFINED) => 1.0,
                Some(u) => {
                    return Err(DemError::format(
                        name,
                        format!("unsupported linear unit EPSG:{u} of the projected CRS; supported: metre (9001), foot (9002), US survey foot (9003)"),
                    ))
                }
            };
            Ok(Crs::Projected {
                epsg: key(PROJECTED_CS_TYPE)
                    .filter(|c| *c != USER_DEFINED)
                    .map(u32::from),
                unit_m,
            })
        }
        Some(MODEL_GEOGRAPHIC) => {
            match key(GEOG_ANGULAR_UNITS) {
                None | Some(UNIT_DEGREE) => {}
                Some(u) => {
                    return Err(DemError::format(
                        name,
                        format!("unsupported angular unit EPSG:{u} of the geographic CRS; supported: degree (9102)"),
                    ))
                }
            }
            Ok(Crs::Geographic {
                epsg: key(GEOGRAPHIC_TYPE)
                    .filter(|c| *c != USER_DEFINED)
                    .map(u32::from),
            })
        }
        Some(m) => Err(DemError::format(
            name,
            format!("unsupported model type {m} (GTModelTypeGeoKey); supported: projected (1) and geographic (2)"),
        )),
        None => Err(DemError::format(
            name,
            "missing georeferencing: the GeoKeyDirectory has no model type (projected or geographic)",
        )),
    }
}

/// The cells, a strip or tile at a time, into `b`.
fn read_cells<R: Read + Seek>(
    name: &str,
    d: &mut Tiff<R>,
    b: &mut DemBuilder,
    nodata: Option<f64>,
) -> Result<(), DemError> {
    let (w, h) = (b.cols(), b.rows());
    let chunks = match d.get_chunk_type() {
        ChunkType::Strip => d.strip_count(),
        ChunkType::Tile => d.tile_count(),
    }
    .map_err(|e| tiff_err(name, "chunk count", e))?;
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
            .map_err(|e| tiff_err(name, &format!("cannot decode chunk {k}"), e))?;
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
                        name,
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
                    name,
                    "unsupported sample type in the image data",
                ))
            }
        }
    }
    Ok(())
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
