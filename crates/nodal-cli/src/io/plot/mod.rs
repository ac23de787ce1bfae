//! Pictures, drawn with `plotters`' bitmap backend and encoded with `png`, all pure Rust: text
//! is rendered by `ab_glyph` from DejaVu Sans, which the program embeds
//! (`assets/DejaVuSans.ttf`, licence in `assets/LICENSE-DejaVu.txt`), so no font or library of
//! the system is needed.
//!
//! - [`convergence`]: `convergence.png` of a study, error measures against the spacing;
//! - [`command`]: `nodal plot`, a frame of an output directory as coloured particles, with the
//!   energy history of a dynamics run ([`frame`], [`energy`], read back by [`read`]).

pub mod colour;
pub mod command;
pub mod convergence;
pub mod energy;
pub mod frame;
pub mod history;
pub mod read;
pub mod run_pictures;
pub mod ticks;

use std::sync::OnceLock;

use anyhow::anyhow;
use plotters::coord::Shift;
use plotters::prelude::{
    BitMapBackend, DrawingArea, IntoDrawingArea, IntoFont, TextStyle, BLACK, WHITE,
};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontStyle, RGBColor};

pub use command::{plot, FrameChoice, PlotOptions, PlotReport};
pub use convergence::{write_convergence_png, ConvergenceSeries, HEIGHT, WIDTH};

/// The family the embedded font is registered under: plotters' default, so every text uses it.
const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");

/// Colour-blind-safe colours (Okabe–Ito, without the yellow that is unreadable on white).
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
];

/// Registers the embedded font once per process.
fn ensure_font() -> anyhow::Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok());
    if ok {
        Ok(())
    } else {
        Err(anyhow!("the embedded font cannot be read"))
    }
}

/// Height of the title strip of a picture.
const TITLE: u32 = 44;

/// The drawing area of a bitmap picture.
type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// A PNG `width` pixels wide: `title` centred in a strip of [`TITLE`] pixels over a white body
/// `body_height` high, which `draw` fills.
fn titled_png(
    title: &str,
    width: u32,
    body_height: u32,
    draw: impl FnOnce(&Area<'_>) -> anyhow::Result<()>,
) -> anyhow::Result<Vec<u8>> {
    ensure_font()?;
    let height = TITLE + body_height;
    let mut pixels = vec![255u8; (width * height * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (width, height)).into_drawing_area();
        root.fill(&WHITE)?;
        let (head, body) = root.split_vertically(TITLE);
        let style = TextStyle::from((FONT, 22).into_font())
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center));
        head.draw_text(title, &style, ((width / 2) as i32, (TITLE / 2) as i32 + 2))?;
        draw(&body)?;
        root.present()?;
    }
    encode_png(&pixels, width, height)
}

/// Encodes an RGB buffer of `width`×`height` pixels as PNG.
fn encode_png(rgb: &[u8], width: u32, height: u32) -> anyhow::Result<Vec<u8>> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(rgb)?;
    writer.finish()?;
    Ok(out)
}

#[cfg(test)]
pub(crate) mod test_support {
    /// Decodes a PNG into (width, height, RGB pixels).
    pub fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb);
        buf.truncate(info.buffer_size());
        (info.width, info.height, buf)
    }
}
