//! The path animation as GIF bytes: frames rendered in memory, quantised to a fixed palette,
//! encoded with `image`'s GIF encoder.

use crate::path::{AnimationFrame, CspacePathFigure, WorkspacePathFigure, sample_along};
use crate::{PlotError, WorkspaceRect, palette, render_rgb};
use cspace_collision::World;
use cspace_map::CspaceMap;
use cspace_prm::Path;
use image::codecs::gif::{GifEncoder, Repeat};
use image::{Delay, Frame, RgbImage, RgbaImage};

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
    sample_along(&world.arm().joint_space(), &path.configs, frames)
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
    let delay = Delay::from_numer_denom_ms(options.frame_ms.max(10), 1);
    let mut out = Vec::new();
    {
        let mut encoder = GifEncoder::new_with_speed(&mut out, 10);
        encoder
            .set_repeat(Repeat::Infinite)
            .map_err(|e| PlotError::Encode(e.to_string()))?;
        for q in animation_configurations(world, path, options.frames) {
            let figure = animation_frame(world, rect, map, path, &q)?;
            let rgb = render_rgb(&figure, options.width, options.height)?;
            let frame = Frame::from_parts(quantize(&rgb), 0, 0, delay);
            encoder
                .encode_frame(frame)
                .map_err(|e| PlotError::Encode(e.to_string()))?;
        }
    }
    Ok(out)
}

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

/// Snaps every pixel that is not a palette colour to a 6×6×6 colour cube, so a frame has at
/// most 216 + palette colours (< 256) and the GIF encoder keeps them exactly instead of running
/// a slow quantiser.
fn quantize(rgb: &RgbImage) -> RgbaImage {
    let exact = exact_colors();
    let snap = |v: u8| ((v as u16 + 25) / 51 * 51) as u8;
    let mut out = RgbaImage::new(rgb.width(), rgb.height());
    for (src, dst) in rgb.pixels().zip(out.pixels_mut()) {
        let c = src.0;
        let c = if exact.binary_search(&c).is_ok() {
            c
        } else {
            [snap(c[0]), snap(c[1]), snap(c[2])]
        };
        dst.0 = [c[0], c[1], c[2], 255];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantised_frames_have_few_colours_and_keep_the_palette() {
        let mut img = RgbImage::new(64, 64);
        for (x, y, px) in img.enumerate_pixels_mut() {
            px.0 = [(x * 4) as u8, (y * 4) as u8, ((x + y) * 2) as u8];
        }
        img.put_pixel(3, 3, image::Rgb(palette::rgb(palette::PATH)));
        let q = quantize(&img);
        let colors: std::collections::BTreeSet<[u8; 4]> = q.pixels().map(|p| p.0).collect();
        assert!(colors.len() <= 256);
        assert!(exact_colors().len() + 216 <= 256);
        assert_eq!(&q.get_pixel(3, 3).0[..3], &palette::rgb(palette::PATH));
        // Snapping moves a channel by at most half a cube step.
        for (a, b) in img.pixels().zip(q.pixels()) {
            for k in 0..3 {
                assert!((a.0[k] as i32 - b.0[k] as i32).abs() <= 26);
            }
        }
    }
}
