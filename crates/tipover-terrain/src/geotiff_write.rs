//! Writing the risk map as a GeoTIFF with the input's georeferencing: f32
//! bands, pixel-interleaved, in strips written as the bands of rows come
//! (so nothing but one band of rows is held), with ModelPixelScale,
//! ModelTiepoint and the GeoKeyDirectory of the input, GDAL_NODATA, and
//! the bands' names in GDAL_METADATA (QGIS shows them). BigTIFF when the
//! file would pass 4 GB.

use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use tiff::encoder::colortype::ColorType;
use tiff::encoder::{TiffEncoder, TiffKind, TiffKindBig, TiffKindStandard};
use tiff::tags::{PhotometricInterpretation, SampleFormat, Tag};

use crate::dem::{Crs, Dem, GeoKeys};

/// The nodata value written.
pub const NODATA: f32 = -9999.0;

/// Tags of GeoTIFF and GDAL (OGC 19-008r4; GDAL's TIFF driver).
const GEO_DOUBLE_PARAMS: u16 = 34736;
const GEO_ASCII_PARAMS: u16 = 34737;
const GDAL_METADATA: u16 = 42112;
const GDAL_NODATA: u16 = 42113;

/// Four f32 samples per pixel, grey (each a band of its own in GDAL).
#[derive(Debug)]
pub struct Bands4;

impl ColorType for Bands4 {
    type Inner = f32;
    const TIFF_VALUE: PhotometricInterpretation = PhotometricInterpretation::BlackIsZero;
    const BITS_PER_SAMPLE: &'static [u16] = &[32, 32, 32, 32];
    const SAMPLE_FORMAT: &'static [SampleFormat] = &[SampleFormat::IEEEFP; 4];
    fn horizontal_predict(row: &[f32], result: &mut Vec<f32>) {
        result.extend_from_slice(row);
    }
}

/// The GeoKeys for a DEM that came without them (an ASCII grid).
fn keys_of(crs: &Crs) -> GeoKeys {
    // Header: version 1, revision 1.0; then (key, location, count, value).
    let mut d: Vec<u16> = vec![1, 1, 0, 0];
    let mut key = |k: u16, v: u16| d.extend([k, 0, 1, v]);
    match crs {
        Crs::Projected { epsg, .. } => {
            key(1024, 1);
            key(1025, 1);
            key(
                3072,
                epsg.and_then(|e| u16::try_from(e).ok()).unwrap_or(32767),
            );
        }
        Crs::Geographic { epsg } => {
            key(1024, 2);
            key(1025, 1);
            key(
                2048,
                epsg.and_then(|e| u16::try_from(e).ok()).unwrap_or(32767),
            );
        }
        Crs::UnknownMetres => {
            // A user-defined projected CRS in metres.
            key(1024, 1);
            key(1025, 1);
            key(3072, 32767);
            key(3076, 9001);
        }
    }
    d[3] = ((d.len() - 4) / 4) as u16;
    GeoKeys {
        directory: d,
        doubles: Vec::new(),
        ascii: String::new(),
    }
}

#[derive(Clone)]
struct Header {
    cols: u32,
    rows: u32,
    rows_per_strip: u32,
    scale: [f64; 3],
    tiepoint: [f64; 6],
    keys: GeoKeys,
    metadata: String,
}

/// Error while writing.
#[derive(Debug, thiserror::Error)]
#[error("{file}: cannot write the GeoTIFF: {problem}")]
pub struct WriteError {
    /// The file.
    pub file: String,
    /// What went wrong.
    pub problem: String,
}

/// Write a GeoTIFF at `path` with the georeferencing (and size) of `dem`
/// and four f32 bands named `names`, in strips of `rows_per_strip` rows.
/// `produce` is handed a function that writes the next strip (four
/// interleaved samples per cell, `rows_per_strip` rows, the last strip
/// shorter) and must write them all; nothing but the strip in hand is held.
pub fn write_bands<E: From<WriteError>>(
    path: &Path,
    dem: &Dem,
    names: &[&str; 4],
    rows_per_strip: usize,
    produce: impl FnOnce(&mut dyn FnMut(&[f32]) -> Result<(), WriteError>) -> Result<(), E>,
) -> Result<(), E> {
    let file_name = path.display().to_string();
    let err = |e: &dyn std::fmt::Display| WriteError {
        file: file_name.clone(),
        problem: e.to_string(),
    };
    let (cols, rows) = (dem.cols(), dem.rows());
    let g = &dem.georef;
    if g.dy > 0.0 {
        return Err(err(&"the DEM's rows run north; only north-up rasters are written").into());
    }
    let keys = g.geokeys.clone().unwrap_or_else(|| keys_of(&g.crs));
    let point = geokey(&keys.directory, 1025) == Some(2);
    // The tiepoint: cell (0, 0)'s corner (pixel is area) or centre (point).
    let (tx, ty) = if point {
        (g.x0, g.y0)
    } else {
        (g.x0 - 0.5 * g.dx, g.y0 - 0.5 * g.dy)
    };
    let mut metadata = String::from("<GDALMetadata>");
    for (i, n) in names.iter().enumerate() {
        metadata.push_str(&format!(
            "<Item name=\"DESCRIPTION\" sample=\"{i}\" role=\"description\">{n}</Item>"
        ));
    }
    metadata.push_str("</GDALMetadata>");
    let header = Header {
        cols: cols as u32,
        rows: rows as u32,
        rows_per_strip: rows_per_strip.max(1) as u32,
        scale: [g.dx, -g.dy, 0.0],
        tiepoint: [0.0, 0.0, 0.0, tx, ty, 0.0],
        keys,
        metadata,
    };
    let file = BufWriter::new(File::create(path).map_err(|e| err(&e))?);
    // 16 bytes a cell; classic TIFF offsets end at 4 GB.
    if (cols as u64) * (rows as u64) * 16 > 3_900_000_000 {
        let enc = TiffEncoder::new_big(file).map_err(|e| err(&e))?;
        write_with::<TiffKindBig, E>(enc, &header, &file_name, produce)
    } else {
        let enc = TiffEncoder::new(file).map_err(|e| err(&e))?;
        write_with::<TiffKindStandard, E>(enc, &header, &file_name, produce)
    }
}

fn write_with<K: TiffKind, E: From<WriteError>>(
    mut enc: TiffEncoder<BufWriter<File>, K>,
    h: &Header,
    file: &str,
    produce: impl FnOnce(&mut dyn FnMut(&[f32]) -> Result<(), WriteError>) -> Result<(), E>,
) -> Result<(), E> {
    let err = |e: tiff::TiffError| WriteError {
        file: file.to_string(),
        problem: e.to_string(),
    };
    let mut img = enc.new_image::<Bands4>(h.cols, h.rows).map_err(err)?;
    img.rows_per_strip(h.rows_per_strip).map_err(err)?;
    write_geo_tags(img.encoder(), h).map_err(err)?;
    {
        let mut emit = |data: &[f32]| img.write_strip(data).map_err(err);
        produce(&mut emit)?;
    }
    img.finish().map_err(err)?;
    Ok(())
}

fn write_geo_tags<W: Write + Seek, K: TiffKind>(
    d: &mut tiff::encoder::DirectoryEncoder<'_, W, K>,
    h: &Header,
) -> tiff::TiffResult<()> {
    d.write_tag(Tag::ModelPixelScaleTag, &h.scale[..])?;
    d.write_tag(Tag::ModelTiepointTag, &h.tiepoint[..])?;
    d.write_tag(Tag::GeoKeyDirectoryTag, &h.keys.directory[..])?;
    if !h.keys.doubles.is_empty() {
        d.write_tag(Tag::Unknown(GEO_DOUBLE_PARAMS), &h.keys.doubles[..])?;
    }
    if !h.keys.ascii.is_empty() {
        d.write_tag(Tag::Unknown(GEO_ASCII_PARAMS), &h.keys.ascii[..])?;
    }
    d.write_tag(Tag::ExtraSamples, &[0u16, 0, 0][..])?;
    d.write_tag(Tag::Unknown(GDAL_METADATA), &h.metadata[..])?;
    d.write_tag(Tag::Unknown(GDAL_NODATA), &format!("{NODATA}")[..])?;
    Ok(())
}

fn geokey(dir: &[u16], id: u16) -> Option<u16> {
    let n = *dir.get(3)? as usize;
    (0..n).find_map(|k| {
        let e = dir.get(4 + 4 * k..8 + 4 * k)?;
        (e[0] == id && e[1] == 0).then_some(e[3])
    })
}
