//! PNG figures: an SVG document from the figure writers ([`crate::plot`], the
//! map's heat map) rendered to PNG by `resvg` (cargo feature `png`, on by
//! default), for `--png FILE` and the explorer's export.
//!
//! Conventions:
//! - Size: [`SCALE`] pixels per SVG user unit (2: a 960 × 640 px figure for
//!   a 480 × 320 SVG, sharp on a projector), reduced so neither side exceeds
//!   [`MAX_SIDE`] px. The background is what the SVG paints (every figure
//!   paints white); anything unpainted is transparent.
//! - Text is drawn with the system's fonts (fontconfig's folders, read by
//!   `fontdb`). The figures ask for "DejaVu Sans, Helvetica, Arial,
//!   sans-serif"; when none of these is installed the generic `sans-serif`
//!   is mapped onto the first font found. A system with no font at all is an
//!   error ([`PngError::NoFonts`]), never a PNG without its text.
//! - A build without the feature refuses with [`PngError::NotBuilt`].

/// Pixels per SVG user unit.
pub const SCALE: f32 = 2.0;

/// The largest side of a PNG, px (the scale is lowered to fit).
pub const MAX_SIDE: f32 = 8192.0;

/// Whether this build renders PNG (the cargo feature `png`).
pub const AVAILABLE: bool = cfg!(feature = "png");

/// Why a figure could not be rendered as PNG.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PngError {
    /// Built without the cargo feature `png`.
    #[error(
        "this build of gearscope renders no PNG (it was built without the cargo feature `png`); \
         write the SVG instead, or rebuild with the default features"
    )]
    NotBuilt,
    /// No font on this system: the text could not be drawn.
    #[error(
        "no font found on this system, so the PNG's text cannot be drawn: install one \
         (Debian/Ubuntu: apt-get install fonts-dejavu-core), or write the SVG instead"
    )]
    NoFonts,
    /// The SVG could not be read (a bug in the figure writer).
    #[error("the SVG figure cannot be read: {reason}")]
    Svg {
        /// The parser's message.
        reason: String,
    },
    /// The SVG has no drawable size.
    #[error("the SVG figure has no drawable size ({width} × {height})")]
    Size {
        /// The SVG's width, user units.
        width: f32,
        /// The SVG's height, user units.
        height: f32,
    },
    /// The encoder failed.
    #[error("PNG encoding failed: {reason}")]
    Encode {
        /// The encoder's message.
        reason: String,
    },
}

/// The PNG bytes of the SVG document `svg` (see the module conventions).
#[cfg(feature = "png")]
pub fn svg_to_png(svg: &str) -> Result<Vec<u8>, PngError> {
    use resvg::{tiny_skia, usvg};

    let mut options = usvg::Options::default();
    let fonts = options.fontdb_mut();
    fonts.load_system_fonts();
    let first = fonts
        .faces()
        .find_map(|f| f.families.first().map(|(n, _)| n.clone()));
    let Some(first) = first else {
        return Err(PngError::NoFonts);
    };
    let wanted = ["DejaVu Sans", "Helvetica", "Arial"];
    let has = |name: &str| {
        fonts
            .faces()
            .any(|f| f.families.iter().any(|(n, _)| n == name))
    };
    let family = wanted
        .into_iter()
        .find(|n| has(n))
        .map_or(first, str::to_string);
    fonts.set_sans_serif_family(family);

    let tree = usvg::Tree::from_str(svg, &options).map_err(|e| PngError::Svg {
        reason: e.to_string(),
    })?;
    let size = tree.size();
    let (width, height) = (size.width(), size.height());
    let scale = SCALE.min(MAX_SIDE / width.max(height));
    let px = |v: f32| (v * scale).ceil() as u32;
    let Some(mut pixmap) = tiny_skia::Pixmap::new(px(width), px(height)) else {
        return Err(PngError::Size { width, height });
    };
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| PngError::Encode {
        reason: e.to_string(),
    })
}

/// The PNG bytes of the SVG document `svg`: this build has no renderer.
#[cfg(not(feature = "png"))]
pub fn svg_to_png(_svg: &str) -> Result<Vec<u8>, PngError> {
    Err(PngError::NotBuilt)
}

#[cfg(all(test, feature = "png"))]
mod tests {
    use super::*;
    use crate::plot::{Figure, Panel, Series};
    use resvg::tiny_skia::Pixmap;

    /// A titled one-panel figure, as the CLI draws them.
    fn figure() -> String {
        let points = (0..200).map(|i| f64::from(i) / 20.0).map(|x| (x, x.sin()));
        let mut panel = Panel::new("x(τ)", "τ / T", "x");
        panel.series.push(Series::line("x", points.collect()));
        Figure {
            title: "A figure title".into(),
            columns: 1,
            panels: vec![panel],
            ..Figure::default()
        }
        .to_svg()
    }

    fn dark(p: &Pixmap, x0: u32, x1: u32, y0: u32, y1: u32) -> usize {
        let mut n = 0;
        for y in y0..y1 {
            for x in x0..x1 {
                let c = p.pixel(x, y).unwrap();
                if c.alpha() > 200 && u32::from(c.red()) + u32::from(c.green()) < 160 {
                    n += 1;
                }
            }
        }
        n
    }

    #[test]
    fn renders_at_twice_the_svg_size_with_its_title_drawn() {
        let svg = figure();
        let png = svg_to_png(&svg).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let p = Pixmap::decode_png(&png).unwrap();
        // The SVG is one 480 × 320 panel below the 30 px title strip.
        assert_eq!((p.width(), p.height()), (960, 700));
        // The white background is painted everywhere.
        assert!(p.pixels().iter().all(|c| c.alpha() == 255));
        // The title strip holds only the title: its dark pixels are text.
        let title = dark(&p, 0, p.width(), 0, 60);
        assert!(title > 300, "{title} dark pixels in the title strip");
        // The left and right thirds of the strip are empty (the title is centred).
        assert_eq!(dark(&p, 0, 200, 0, 60), 0);
        assert_eq!(dark(&p, 760, 960, 0, 60), 0);
    }

    #[test]
    fn a_broken_svg_is_an_error_not_a_blank_image() {
        let e = svg_to_png("<svg xmlns=\"http://www.w3.org/2000/svg\"").unwrap_err();
        assert!(matches!(e, PngError::Svg { .. }), "{e}");
    }
}
