//! [`Image`]: an RGB8 picture, written as PNG ([`Image::to_png`]) or, several of them, as one
//! looping animated GIF ([`gif()`]).
//!
//! Both encoders are deterministic: the same pixels give the same bytes. The GIF's palette is one
//! global palette of at most 255 colours chosen by median cut over every frame's colours (5 bits
//! per channel), each pixel mapped to the colour of its box (the count-weighted mean of the
//! colours in it); index 255 is transparent and marks the
//! pixels a frame leaves as the frame before drew them, so that each frame stores only the
//! rectangle that changed.

use crate::Error;

/// An 8-bit RGB image, rows top to bottom, pixels left to right.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` pixels, row-major from the top-left corner.
    pub pixels: Vec<[u8; 3]>,
}

impl Image {
    /// An image of one colour.
    #[must_use]
    pub fn filled(width: u32, height: u32, color: [u8; 3]) -> Image {
        Image {
            width,
            height,
            pixels: vec![color; width as usize * height as usize],
        }
    }

    /// The pixel in column `x`, row `y` (from the top).
    ///
    /// # Panics
    /// If `(x, y)` is outside the image.
    #[must_use]
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        assert!(x < self.width && y < self.height, "pixel outside the image");
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// The image as a PNG file (8-bit RGB, no metadata, so the bytes depend on the pixels only).
    ///
    /// # Errors
    /// The encoder's error (which an image of a valid size does not give).
    pub fn to_png(&self) -> Result<Vec<u8>, Error> {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, self.width, self.height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc
            .write_header()
            .map_err(|e| Error::new(format!("PNG encoding: {e}")))?;
        w.write_image_data(self.pixels.as_flattened())
            .map_err(|e| Error::new(format!("PNG encoding: {e}")))?;
        w.finish()
            .map_err(|e| Error::new(format!("PNG encoding: {e}")))?;
        Ok(out)
    }
}

/// The transparent palette index of [`gif`]'s frames.
const TRANSPARENT: u8 = 255;

/// A colour's 5-bit-per-channel histogram bin.
fn bin(c: [u8; 3]) -> usize {
    (usize::from(c[0] >> 3) << 10) | (usize::from(c[1] >> 3) << 5) | usize::from(c[2] >> 3)
}

/// A median-cut box over histogram bins: the bins it holds.
struct Cut {
    bins: Vec<usize>,
}

impl Cut {
    /// The channel (0 red, 1 green, 2 blue) of the widest range and that range.
    fn widest(&self) -> (usize, usize) {
        (0..3)
            .map(|ch| {
                let v = self.bins.iter().map(|&b| (b >> (10 - 5 * ch)) & 31);
                let (lo, hi) = v.fold((31, 0), |(lo, hi), x| (lo.min(x), hi.max(x)));
                (ch, hi.saturating_sub(lo))
            })
            .max_by_key(|&(ch, r)| (r, usize::MAX - ch))
            .unwrap_or((0, 0))
    }
}

/// At most 255 colours for the pixels of `frames`: median cut over the 5-bit histogram, each
/// box's colour the count-weighted mean of the exact colours in it. Returns the palette and, for
/// each of the 32768 bins, its palette index.
fn palette(frames: &[Image]) -> (Vec<[u8; 3]>, Vec<u8>) {
    let mut count = vec![0u64; 1 << 15];
    let mut sum = vec![[0u64; 3]; 1 << 15];
    for f in frames {
        for &p in &f.pixels {
            let b = bin(p);
            count[b] += 1;
            for ch in 0..3 {
                sum[b][ch] += u64::from(p[ch]);
            }
        }
    }
    let used: Vec<usize> = (0..count.len()).filter(|&b| count[b] > 0).collect();
    let mut cuts = vec![Cut { bins: used }];
    while cuts.len() < 255 {
        // Split the box with the most pixels among those that can still be split (ties: the
        // first), at the weighted median of its widest channel.
        let pick = cuts
            .iter()
            .enumerate()
            .filter(|(_, c)| c.bins.len() > 1)
            .max_by_key(|(i, c)| {
                (
                    c.bins.iter().map(|&b| count[b]).sum::<u64>(),
                    usize::MAX - i,
                )
            })
            .map(|(i, _)| i);
        let Some(i) = pick else { break };
        let (ch, _) = cuts[i].widest();
        let shift = 10 - 5 * ch;
        let mut bins = std::mem::take(&mut cuts[i].bins);
        bins.sort_by_key(|&b| ((b >> shift) & 31, b));
        let total: u64 = bins.iter().map(|&b| count[b]).sum();
        let mut acc = 0;
        let mut at = bins.len() - 1;
        for (k, &b) in bins.iter().enumerate() {
            acc += count[b];
            if 2 * acc >= total {
                at = k + 1;
                break;
            }
        }
        let at = at.clamp(1, bins.len() - 1);
        let rest = bins.split_off(at);
        cuts[i].bins = bins;
        cuts.push(Cut { bins: rest });
    }
    let mut colors = Vec::with_capacity(cuts.len());
    let mut index = vec![0u8; 1 << 15];
    for (i, c) in cuts.iter().enumerate() {
        let n: u64 = c.bins.iter().map(|&b| count[b]).sum();
        let mut s = [0u64; 3];
        for &b in &c.bins {
            for ch in 0..3 {
                s[ch] += sum[b][ch];
            }
            index[b] = i as u8;
        }
        colors.push(s.map(|v| ((v + n / 2) / n.max(1)) as u8));
    }
    (colors, index)
}

/// The frames as one animated GIF that loops forever. Frame `i` shows for the time from
/// `times[i]` to `times[i + 1]` (seconds; the last frame as long as the one before it, or 0.1 s
/// for a single frame), rounded so that the rounding does not accumulate (GIF counts hundredths of
/// a second).
///
/// # Errors
/// No frames, frames of different sizes, `times` not one per frame, an image larger than 65535
/// pixels on a side, or the encoder's error.
pub fn gif(frames: &[Image], times: &[f64]) -> Result<Vec<u8>, Error> {
    let Some(first) = frames.first() else {
        return Err(Error::new("a GIF needs at least one frame"));
    };
    let (w, h) = (first.width, first.height);
    if frames.iter().any(|f| f.width != w || f.height != h) {
        return Err(Error::new("the GIF's frames are not all the same size"));
    }
    if times.len() != frames.len() {
        return Err(Error::new(format!(
            "{} frame times for {} frames",
            times.len(),
            frames.len()
        )));
    }
    let (Ok(w16), Ok(h16)) = (u16::try_from(w), u16::try_from(h)) else {
        return Err(Error::new(format!(
            "a GIF is at most 65535 pixels on a side, not {w}x{h}"
        )));
    };
    let (colors, index) = palette(frames);
    let mut flat: Vec<u8> = colors.iter().flatten().copied().collect();
    flat.resize(256 * 3, 0);
    let hundredths = |t: f64| (t * 100.0).round() as i64;
    let delay = |i: usize| -> u16 {
        let d = if i + 1 < times.len() {
            hundredths(times[i + 1]) - hundredths(times[i])
        } else if i > 0 {
            hundredths(times[i]) - hundredths(times[i - 1])
        } else {
            10
        };
        d.clamp(1, i64::from(u16::MAX)) as u16
    };
    let err = |e: gif::EncodingError| Error::new(format!("GIF encoding: {e}"));
    let mut out = Vec::new();
    {
        let mut enc = gif::Encoder::new(&mut out, w16, h16, &flat).map_err(err)?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(err)?;
        let mut prev: Option<Vec<u8>> = None;
        for (i, f) in frames.iter().enumerate() {
            let cur: Vec<u8> = f.pixels.iter().map(|&p| index[bin(p)]).collect();
            let frame = match &prev {
                None => gif::Frame {
                    width: w16,
                    height: h16,
                    buffer: std::borrow::Cow::Borrowed(&cur),
                    delay: delay(i),
                    dispose: gif::DisposalMethod::Keep,
                    ..gif::Frame::default()
                },
                Some(p) => delta_frame(p, &cur, w as usize, h as usize, delay(i)),
            };
            enc.write_frame(&frame).map_err(err)?;
            prev = Some(cur);
        }
    }
    Ok(out)
}

/// The rectangle of `cur` that differs from `prev`, with the unchanged pixels in it transparent
/// (a 1x1 transparent frame when nothing changed).
fn delta_frame(prev: &[u8], cur: &[u8], w: usize, h: usize, delay: u16) -> gif::Frame<'static> {
    let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0, 0);
    for y in 0..h {
        for x in 0..w {
            if prev[y * w + x] != cur[y * w + x] {
                (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x + 1), y1.max(y + 1));
            }
        }
    }
    if x0 >= x1 {
        (x0, y0, x1, y1) = (0, 0, 1, 1);
    }
    let mut buffer = Vec::with_capacity((x1 - x0) * (y1 - y0));
    for y in y0..y1 {
        for x in x0..x1 {
            let (p, c) = (prev[y * w + x], cur[y * w + x]);
            buffer.push(if p == c { TRANSPARENT } else { c });
        }
    }
    gif::Frame {
        left: x0 as u16,
        top: y0 as u16,
        width: (x1 - x0) as u16,
        height: (y1 - y0) as u16,
        buffer: std::borrow::Cow::Owned(buffer),
        delay,
        transparent: Some(TRANSPARENT),
        dispose: gif::DisposalMethod::Keep,
        ..gif::Frame::default()
    }
}
