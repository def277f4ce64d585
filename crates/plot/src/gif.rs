//! The path animation as GIF bytes: frames rendered in memory, quantised to a fixed palette,
//! encoded with `image`'s GIF encoder.

use crate::path::{AnimationFrame, CspacePathFigure, WorkspacePathFigure};
use crate::{PlotError, WorkspaceRect, palette, render_rgb};
use cspace_collision::World;
use cspace_map::CspaceMap;
use cspace_prm::Path;
use image::RgbImage;

/// The most frames an animation may have.
pub const MAX_FRAMES: usize = 240;

/// Size and pace of the path animation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GifOptions {
    /// Canvas width, pixels (two panels side by side).
    pub width: u32,
    /// Canvas height, pixels.
    pub height: u32,
    /// Number of frames, `2..=MAX_FRAMES`; the arm moves equal joint-space distances between
    /// them, from the start (first frame) to the goal (last frame).
    pub frames: usize,
    /// How long each frame shows, milliseconds.
    pub frame_ms: u32,
}

impl Default for GifOptions {
    fn default() -> Self {
        Self {
            width: 640,
            height: 320,
            frames: 100,
            frame_ms: 50,
        }
    }
}

/// The configurations the frames of an animation of `path` show.
pub fn animation_configurations(world: &World, path: &Path, frames: usize) -> Vec<Vec<f64>> {
    path.sample(&world.arm().joint_space(), frames)
}

/// The figure of frame `q` of the animation (workspace left, C-space with the marker right).
pub fn animation_frame<'a>(
    world: &'a World,
    rect: WorkspaceRect,
    map: &'a CspaceMap,
    path: &'a Path,
    q: &[f64],
) -> Result<AnimationFrame<'a>, PlotError> {
    let workspace = WorkspacePathFigure::new(world, rect, path)?.at(q)?;
    let title = format!("Arm at θ = {} rad", crate::workspace::format_q(q));
    let cspace = CspacePathFigure::new(map, path)?
        .with_marker(q)?
        .with_title("C-space: path and arm");
    Ok(AnimationFrame {
        workspace: workspace.with_title(title),
        cspace,
    })
}

/// The animated GIF of the arm moving along `path` in `world` (left) with a marker moving along
/// the path in the C-space `map` (right), looping forever.
///
/// Frames share one global palette (the [`palette`] colours exactly, everything else — text
/// anti-aliasing — snapped to a 6×6×6 colour cube), and each frame after the first stores only
/// the rectangle that changed, with unchanged pixels transparent, so the file stays small.
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_collision::{Circle, Exact, Obstacle, World};
/// use cspace_map::{MapRequest, Progress, build_map};
/// use cspace_plot::{GifOptions, WorkspaceRect, path_gif};
/// use cspace_prm::Path;
/// use nalgebra::Point2;
///
/// let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?;
/// let world = World::new(arm, vec![Obstacle::Circle(Circle::new(Point2::new(0.85, 0.5), 0.1)?)]);
/// let map = build_map(&Exact::new(world.clone()), &MapRequest::new(64).progress(Progress::Hidden))?;
/// let path = Path::new(&world.arm().joint_space(), vec![vec![1.0, 0.5], vec![2.5, 1.5]]);
/// let rect = WorkspaceRect::new(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0))?;
/// let options = GifOptions { frames: 4, ..GifOptions::default() };
/// let gif = path_gif(&world, rect, &map, &path, &options)?;
/// assert_eq!(&gif[..6], b"GIF89a");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn path_gif(
    world: &World,
    rect: WorkspaceRect,
    map: &CspaceMap,
    path: &Path,
    options: &GifOptions,
) -> Result<Vec<u8>, PlotError> {
    if !(2..=MAX_FRAMES).contains(&options.frames) {
        return Err(PlotError::Invalid(format!(
            "an animation needs 2 to {MAX_FRAMES} frames, got {}",
            options.frames
        )));
    }
    // render_rgb checks the size; GIF sides are 16-bit.
    let (w, h) = (options.width, options.height);
    if w > u16::MAX as u32 || h > u16::MAX as u32 {
        return Err(PlotError::BadSize {
            width: w,
            height: h,
        });
    }
    let configs = animation_configurations(world, path, options.frames);
    let delay = (options.frame_ms.max(10) / 10).min(u16::MAX as u32) as u16;
    let frames = configs.iter().map(|q| {
        Ok((
            render_rgb(&animation_frame(world, rect, map, path, q)?, w, h)?,
            delay,
        ))
    });
    encode_gif(frames, w as u16, h as u16)
}

/// The animation of [`path_gif`] at chosen configurations, each frame shown for its own delay
/// in hundredths of a second (GIF's unit): a trajectory played in real time. `options` gives
/// the size only (`frames` and `frame_ms` are the lengths of `configs` and `delays`).
///
/// # Errors
/// [`PlotError::Invalid`] unless `configs` and `delays` have the same length, from 2 to
/// [`MAX_FRAMES`]; the errors of the frames.
pub fn timed_path_gif(
    world: &World,
    rect: WorkspaceRect,
    map: &CspaceMap,
    path: &Path,
    configs: &[Vec<f64>],
    delays: &[u16],
    options: &GifOptions,
) -> Result<Vec<u8>, PlotError> {
    if !(2..=MAX_FRAMES).contains(&configs.len()) || configs.len() != delays.len() {
        return Err(PlotError::Invalid(format!(
            "a timed animation needs 2 to {MAX_FRAMES} frames, each with a delay: got {} \
             frames and {} delays",
            configs.len(),
            delays.len()
        )));
    }
    let (w, h) = (options.width, options.height);
    if w > u16::MAX as u32 || h > u16::MAX as u32 {
        return Err(PlotError::BadSize {
            width: w,
            height: h,
        });
    }
    let frames = configs.iter().zip(delays).map(|(q, &delay)| {
        Ok((
            render_rgb(&animation_frame(world, rect, map, path, q)?, w, h)?,
            delay,
        ))
    });
    encode_gif(frames, w as u16, h as u16)
}

/// Encodes RGB frames of one size as a looping GIF (see [`path_gif`] for the scheme).
fn encode_gif(
    frames: impl Iterator<Item = Result<(RgbImage, u16), PlotError>>,
    width: u16,
    height: u16,
) -> Result<Vec<u8>, PlotError> {
    let enc = |e: gif::EncodingError| PlotError::Encode(e.to_string());
    let palette = GifPalette::new();
    let mut out = Vec::new();
    {
        let mut encoder =
            gif::Encoder::new(&mut out, width, height, &palette.flat()).map_err(enc)?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(enc)?;
        let mut previous: Option<Vec<u8>> = None;
        for frame in frames {
            let (rgb, delay) = frame?;
            if rgb.dimensions() != (width as u32, height as u32) {
                return Err(PlotError::Encode("frames of different sizes".to_string()));
            }
            let indices: Vec<u8> = rgb.pixels().map(|p| palette.index(p.0)).collect();
            let frame = match &previous {
                None => gif::Frame {
                    width,
                    height,
                    buffer: std::borrow::Cow::Borrowed(&indices),
                    delay,
                    dispose: gif::DisposalMethod::Keep,
                    ..gif::Frame::default()
                },
                Some(prev) => changed_rect(prev, &indices, width, height, delay),
            };
            encoder.write_frame(&frame).map_err(enc)?;
            previous = Some(indices);
        }
    }
    Ok(out)
}

/// The frame that turns `prev` into `next`: the bounding rectangle of the changed pixels, the
/// unchanged ones inside it transparent (a single transparent pixel when nothing changed).
fn changed_rect(
    prev: &[u8],
    next: &[u8],
    width: u16,
    height: u16,
    delay: u16,
) -> gif::Frame<'static> {
    let w = width as usize;
    let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
    for (i, (a, b)) in prev.iter().zip(next).enumerate() {
        if a != b {
            let (x, y) = (i % w, i / w);
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    let mut frame = gif::Frame {
        delay,
        dispose: gif::DisposalMethod::Keep,
        transparent: Some(TRANSPARENT),
        ..gif::Frame::default()
    };
    if x0 == usize::MAX {
        frame.width = 1;
        frame.height = 1;
        frame.buffer = std::borrow::Cow::Owned(vec![TRANSPARENT]);
        return frame;
    }
    let mut buffer = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
    for y in y0..=y1 {
        for x in x0..=x1 {
            let i = y * w + x;
            buffer.push(if prev[i] == next[i] {
                TRANSPARENT
            } else {
                next[i]
            });
        }
    }
    frame.left = x0 as u16;
    frame.top = y0 as u16;
    frame.width = (x1 - x0 + 1) as u16;
    frame.height = (y1 - y0 + 1).min(height as usize) as u16;
    frame.buffer = std::borrow::Cow::Owned(buffer);
    frame
}

/// The palette index meaning "unchanged since the previous frame".
const TRANSPARENT: u8 = 255;

/// The palette colours, kept exactly in the GIF.
fn exact_colors() -> Vec<[u8; 3]> {
    let mut colors: Vec<[u8; 3]> = [
        palette::BACKGROUND,
        palette::TEXT,
        palette::OBSTACLE,
        palette::OBSTACLE_OUTLINE,
        palette::COLLIDING,
        palette::JOINT,
        palette::END_EFFECTOR,
        palette::CONFIGURATION,
        palette::TREE_CIRCLE,
        palette::TREE_HIT,
        palette::FREE,
        palette::BLOCKED,
        palette::UNREACHABLE,
        palette::ROADMAP,
        palette::PATH,
        palette::START,
        palette::GOAL,
    ]
    .iter()
    .chain(palette::LINKS.iter())
    .map(|&c| palette::rgb(c))
    .collect();
    colors.sort_unstable();
    colors.dedup();
    colors
}

/// The global GIF palette: the figure palette exactly, then a 6×6×6 colour cube for the rest
/// (anti-aliased text), then the transparent entry at index 255.
struct GifPalette {
    colors: Vec<[u8; 3]>,
    /// Sorted exact colours with their indices.
    exact: Vec<([u8; 3], u8)>,
    /// Palette index of each cube colour.
    cube: [u8; 216],
}

impl GifPalette {
    fn new() -> Self {
        let mut colors = exact_colors();
        let exact: Vec<([u8; 3], u8)> = colors
            .iter()
            .enumerate()
            .map(|(i, &c)| (c, i as u8))
            .collect();
        let mut cube = [0u8; 216];
        for (k, slot) in cube.iter_mut().enumerate() {
            let c = [
                (k / 36) as u8 * 51,
                (k / 6 % 6) as u8 * 51,
                (k % 6) as u8 * 51,
            ];
            *slot = match exact.binary_search_by(|e| e.0.cmp(&c)) {
                Ok(i) => exact[i].1,
                Err(_) => {
                    colors.push(c);
                    (colors.len() - 1) as u8
                }
            };
        }
        debug_assert!(colors.len() <= TRANSPARENT as usize);
        colors.resize(256, [0, 0, 0]);
        Self {
            colors,
            exact,
            cube,
        }
    }

    fn index(&self, c: [u8; 3]) -> u8 {
        match self.exact.binary_search_by(|e| e.0.cmp(&c)) {
            Ok(i) => self.exact[i].1,
            Err(_) => {
                let s = |v: u8| (v as usize + 25) / 51;
                self.cube[s(c[0]) * 36 + s(c[1]) * 6 + s(c[2])]
            }
        }
    }

    #[cfg(test)]
    fn color(&self, index: u8) -> [u8; 3] {
        self.colors[index as usize]
    }

    fn flat(&self) -> Vec<u8> {
        self.colors.iter().flatten().copied().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_palette_keeps_figure_colours_and_snaps_the_rest_closely() {
        let palette = GifPalette::new();
        assert!(
            exact_colors().len() + 216 <= 255,
            "room for the transparent index"
        );
        for c in exact_colors() {
            assert_eq!(palette.color(palette.index(c)), c);
        }
        for r in (0..=255).step_by(5) {
            for g in (0..=255).step_by(15) {
                for b in (0..=255).step_by(15) {
                    let c = [r as u8, g as u8, b as u8];
                    let i = palette.index(c);
                    assert_ne!(i, TRANSPARENT);
                    let got = palette.color(i);
                    for k in 0..3 {
                        assert!((got[k] as i32 - c[k] as i32).abs() <= 26, "{c:?} → {got:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn later_frames_store_only_what_changed() {
        let (w, h) = (40u16, 30u16);
        let mut a = RgbImage::from_pixel(w as u32, h as u32, image::Rgb([255, 255, 255]));
        let mut b = a.clone();
        for x in 10..14 {
            for y in 5..8 {
                b.put_pixel(x, y, image::Rgb(palette::rgb(palette::PATH)));
            }
        }
        a.put_pixel(0, 0, image::Rgb([0, 0, 0]));
        b.put_pixel(0, 0, image::Rgb([0, 0, 0]));
        let c = b.clone(); // a frame with no change at all
        let bytes = encode_gif([(a, 3), (b, 3), (c, 7)].into_iter().map(Ok), w, h).expect("gif");
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::Indexed);
        let mut decoder = options
            .read_info(std::io::Cursor::new(&bytes))
            .expect("decode");
        let mut dims = Vec::new();
        while let Some(f) = decoder.read_next_frame().expect("frame") {
            dims.push((f.left, f.top, f.width, f.height, f.delay));
        }
        assert_eq!(
            dims,
            vec![(0, 0, w, h, 3), (10, 5, 4, 3, 3), (0, 0, 1, 1, 7)]
        );
        // And the composited frames are right.
        let frames =
            image::codecs::gif::GifDecoder::new(std::io::Cursor::new(&bytes)).expect("gif");
        use image::AnimationDecoder;
        let frames = frames.into_frames().collect_frames().expect("frames");
        assert_eq!(frames.len(), 3);
        let last = frames[2].buffer();
        assert_eq!(&last.get_pixel(11, 6).0[..3], &palette::rgb(palette::PATH));
        assert_eq!(&last.get_pixel(0, 0).0[..3], &[0, 0, 0]);
        assert_eq!(&last.get_pixel(30, 20).0[..3], &[255, 255, 255]);
    }
}
