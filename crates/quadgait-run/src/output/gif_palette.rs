//! A GIF clip's colours: one NeuQuant palette (the quantiser the `gif` crate uses) learned from a
//! frame and kept for the frames after it, each pixel mapped through a lookup table on 6 bits a
//! channel. Learning a palette and searching it per pixel is most of a GIF frame's cost (about
//! a core's worth at 1280×720 and 15 frames a second, which the app's recorder takes from the
//! window's software rasteriser); a clip of one scene needs few palettes, so it is learned again
//! only every [`RELEARN_FRAMES`] frames, when the view may have new colours.

/// Frames a palette serves before it is learned again from the frame at hand.
pub const RELEARN_FRAMES: u32 = 30;

/// NeuQuant's sampling factor (1 slowest and best, 30 fastest): every tenth pixel teaches it.
const SAMPLE_FACTOR: i32 = 10;

/// The palette index kept for "unchanged since the last frame" (transparent over it).
pub const TRANSPARENT_INDEX: u8 = 255;

/// Bits a channel keeps in the lookup table's key.
const KEY_BITS: u32 = 6;

/// The palette in use and its lookup table.
pub struct GifPalette {
    /// 255 RGB colours (the 256th index is [`TRANSPARENT_INDEX`]).
    rgb: Vec<u8>,
    /// Palette index per 6-bit-a-channel colour key.
    lut: Vec<u8>,
    frames_left: u32,
}

impl GifPalette {
    /// A palette learned from `rgba` (opaque pixels of one frame).
    pub fn learn(rgba: &[u8]) -> Self {
        let opaque: Vec<u8> = rgba
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect();
        let nq = color_quant::NeuQuant::new(SAMPLE_FACTOR, 255, &opaque);
        let levels = 1usize << KEY_BITS;
        let mut lut = vec![0u8; levels * levels * levels];
        let centre = |k: usize| ((k << (8 - KEY_BITS)) | (1 << (7 - KEY_BITS))) as u8;
        for (key, slot) in lut.iter_mut().enumerate() {
            let (r, g, b) = (
                key >> (2 * KEY_BITS),
                (key >> KEY_BITS) % levels,
                key % levels,
            );
            *slot = nq.index_of(&[centre(r), centre(g), centre(b), 255]) as u8;
        }
        let mut rgb = nq.color_map_rgb();
        rgb.resize(3 * 256, 0);
        GifPalette {
            rgb,
            lut,
            frames_left: RELEARN_FRAMES,
        }
    }

    /// Whether this palette has served its frames and should be learned again.
    pub fn spent(&self) -> bool {
        self.frames_left == 0
    }

    /// The palette's 256 RGB entries, for the frame's local colour table.
    pub fn rgb(&self) -> &[u8] {
        &self.rgb
    }

    /// `rgba`'s palette indices: a pixel whose `unchanged` flag is set becomes
    /// [`TRANSPARENT_INDEX`]; counts one frame served.
    pub fn indices(&mut self, rgba: &[u8], unchanged: impl Fn(usize) -> bool) -> Vec<u8> {
        self.frames_left = self.frames_left.saturating_sub(1);
        let shift = 8 - KEY_BITS;
        rgba.chunks_exact(4)
            .enumerate()
            .map(|(i, p)| {
                if unchanged(i) {
                    return TRANSPARENT_INDEX;
                }
                let key = ((p[0] as usize >> shift) << (2 * KEY_BITS))
                    | ((p[1] as usize >> shift) << KEY_BITS)
                    | (p[2] as usize >> shift);
                self.lut[key]
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A frame of a few flat colours, like the app's panels and floor.
    fn flat_frame(colours: &[[u8; 3]], pixels: usize) -> Vec<u8> {
        (0..pixels)
            .flat_map(|i| {
                let c = colours[i * colours.len() / pixels];
                [c[0], c[1], c[2], 255]
            })
            .collect()
    }

    #[test]
    fn flat_colours_come_back_within_a_key_step() {
        let colours = [[20, 22, 28], [200, 40, 40], [40, 200, 60], [240, 240, 240]];
        let frame = flat_frame(&colours, 4000);
        let mut palette = GifPalette::learn(&frame);
        let idx = palette.indices(&frame, |_| false);
        for (i, &k) in idx.iter().enumerate() {
            assert_ne!(k, TRANSPARENT_INDEX);
            let got = &palette.rgb()[3 * k as usize..3 * k as usize + 3];
            let want = &frame[4 * i..4 * i + 3];
            for (g, w) in got.iter().zip(want) {
                assert!(g.abs_diff(*w) <= 4, "pixel {i}: {got:?} for {want:?}");
            }
        }
    }

    #[test]
    fn unchanged_pixels_are_transparent_and_the_palette_is_relearned_when_spent() {
        let frame = flat_frame(&[[0, 0, 0], [255, 255, 255]], 100);
        let mut palette = GifPalette::learn(&frame);
        for _ in 0..RELEARN_FRAMES - 1 {
            let idx = palette.indices(&frame, |i| i % 2 == 0);
            assert!(idx.iter().step_by(2).all(|&k| k == TRANSPARENT_INDEX));
            assert!(
                idx.iter()
                    .skip(1)
                    .step_by(2)
                    .all(|&k| k != TRANSPARENT_INDEX)
            );
            assert!(!palette.spent());
        }
        palette.indices(&frame, |_| false);
        assert!(palette.spent());
    }
}
