//! `hcs figure N`: the paper's Fig. N drawn as text through [`crate::chart::text`], its
//! plotted series as CSV or JSON, or the figure as SVG through [`crate::chart::svg`].

use crate::chart::svg::Sheet;
use crate::chart::text::Look;
use crate::error::Error;
use crate::figures::{self, Figure, draw, table};
use crate::term::{MarkerKind, Size, use_color};
use crate::theme::Theme;
use clap::{Args, ValueEnum};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;

/// Data formats of `hcs figure` and `hcs export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Csv,
    Json,
    /// A vector figure (SVG), for a paper or slides.
    Svg,
}

/// Arguments of `hcs figure`.
#[derive(Debug, Clone, Args)]
pub struct FigureArgs {
    /// The figure's number, 1 … 12.
    #[arg(value_name = "N", allow_negative_numbers = true, value_parser = figure_number)]
    pub(crate) number: u8,
    /// Size of the picture, WxH: cells as text (default 120x40), px with --format svg
    /// (default 720x540).
    #[arg(long, value_name = "WxH")]
    pub(crate) size: Option<Size>,
    #[command(flatten)]
    pub(crate) drawing: crate::term::Drawing,
    /// Write the plotted series (every curve with its label and parameters: csv, json) or the
    /// figure as SVG instead.
    #[arg(long, value_enum)]
    pub(crate) format: Option<Format>,
    #[command(flatten)]
    pub(crate) framing: Framing,
}

/// How `hcs figure` and `hcs export` frame an SVG.
#[derive(Debug, Clone, Copy, Args)]
pub struct Framing {
    /// With --format svg: the panels alone, without the heading above them and the caption
    /// below (for a paper, whose own caption says them; the SVG's title element keeps the
    /// heading).
    #[arg(long)]
    pub(crate) bare: bool,
}

impl Framing {
    /// Refuses `--bare` for an output that is not an SVG.
    ///
    /// # Errors
    /// A usage [`Error`] naming `--bare`.
    pub(crate) fn check(self, svg: bool) -> Result<Self, Error> {
        if self.bare && !svg {
            return Err(Error::usage(
                "--bare leaves out an SVG's heading and caption (--format svg); text, csv and \
                 json have none to leave out",
            ));
        }
        Ok(self)
    }
}

/// The default picture size.
pub(crate) const DEFAULT_SIZE: Size = Size {
    width: 120,
    height: 40,
};

/// The figure drawn at `size` as text: plain, or with ANSI colour when `color`.
pub fn picture(f: &Figure, size: Size, marker: MarkerKind, color: bool) -> String {
    let theme = if color {
        Theme::builtin_default()
    } else {
        Theme::builtin_default().without_color()
    };
    let look = Look {
        theme: &theme,
        marker,
    };
    let area = Rect::new(0, 0, size.width, size.height);
    let mut buf = Buffer::empty(area);
    draw::figure(f, area, &mut buf, &look);
    if color {
        crate::snapshot::ansi(&buf)
    } else {
        crate::snapshot::plain(&buf)
    }
}

/// The default size of a figure's SVG, px.
pub const SVG_SIZE: Size = Size {
    width: 720,
    height: 540,
};

/// The figure's series in `format` (SVG at [`SVG_SIZE`], framed).
pub fn series(f: &Figure, format: Format) -> String {
    match format {
        Format::Csv => table::csv(&format!("fig{}", f.number), &f.panels),
        Format::Json => table::json(f),
        Format::Svg => svg(f, SVG_SIZE, true),
    }
}

/// The figure as SVG at `size` px: "Fig. N. title", its panels and its caption, or with
/// `framed` false its panels alone.
pub fn svg(f: &Figure, size: Size, framed: bool) -> String {
    crate::chart::svg::render(&Sheet {
        title: &format!("Fig. {}. {}", f.number, f.title),
        caption: &f.caption,
        framed,
        panels: &f.panels,
        width: u32::from(size.width),
        height: u32::from(size.height),
    })
}

/// Parses the number of one of the paper's figures, 1 ..= [`figures::COUNT`] (`hcs figure N`,
/// `hcs snapshot --figure N`), as any count is read ([`crate::args::count_in`]).
///
/// # Errors
/// The reason, naming the range, for clap to print after `invalid value '…' for '<N>'`.
pub(crate) fn figure_number(text: &str) -> Result<u8, String> {
    crate::args::count_in(
        text,
        1,
        u64::from(figures::COUNT),
        "the number of one of the paper's figures",
    )
}

/// Runs `hcs figure`.
///
/// # Errors
/// A usage [`Error`] when N names no figure (which its parser, [`figure_number`], refuses), for
/// `--size` with a data format (csv, json), or for `--bare` without `--format svg`.
pub fn run(args: &FigureArgs) -> Result<String, Error> {
    if args.size.is_some() && matches!(args.format, Some(Format::Csv | Format::Json)) {
        return Err(Error::usage(Size::NOT_FOR_DATA));
    }
    let framing = args.framing.check(args.format == Some(Format::Svg))?;
    let n = args.number;
    let f = figures::paper(n).ok_or_else(|| {
        let why = figure_number(&n.to_string()).err().unwrap_or_default();
        Error::usage(format!("<N> {why}"))
    })?;
    Ok(match args.format {
        Some(Format::Svg) => svg(&f, args.size.unwrap_or(SVG_SIZE), !framing.bare),
        Some(format) => series(&f, format),
        None => {
            let tty = std::io::IsTerminal::is_terminal(&std::io::stdout());
            picture(
                &f,
                args.size.unwrap_or(DEFAULT_SIZE),
                args.drawing.marker_or(MarkerKind::Braille),
                use_color(args.drawing.color, tty),
            )
        }
    })
}
