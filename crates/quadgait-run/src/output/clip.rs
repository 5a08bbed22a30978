//! Clips for slides and supplements: frames (RGBA, one size) written as an animated GIF by the
//! `gif` crate, or as an H.264 MP4 by piping raw frames to `ffmpeg` when it is on PATH. The clip
//! goes to a temp file beside the output and is renamed into place when finished, so a failed or
//! interrupted capture never leaves a broken clip under the asked-for name.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};

use super::TempFile;
use super::gif_palette::{GifPalette, TRANSPARENT_INDEX};

/// What a clip's file name asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClipFormat {
    /// `.gif`.
    Gif,
    /// `.mp4`, through ffmpeg.
    Mp4,
}

impl ClipFormat {
    /// The format `path`'s extension names, if it is a clip's.
    pub fn of(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_string_lossy().to_ascii_lowercase();
        match ext.as_str() {
            "gif" => Some(ClipFormat::Gif),
            "mp4" => Some(ClipFormat::Mp4),
            _ => None,
        }
    }
}

/// Errors writing a clip; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum ClipError {
    /// `ffmpeg` could not be started.
    #[error(
        "writing {path} needs ffmpeg on PATH ({why}); install it (apt install ffmpeg) or write a .gif"
    )]
    NoFfmpeg {
        /// The clip.
        path: PathBuf,
        /// Why it could not start.
        why: String,
    },
    /// Writing or finishing the clip failed.
    #[error("cannot write {path}: {why}")]
    Write {
        /// The clip.
        path: PathBuf,
        /// Why.
        why: String,
    },
}

enum Sink {
    Gif(gif::Encoder<BufWriter<std::fs::File>>),
    Ffmpeg(Child, BufWriter<ChildStdin>),
}

/// A clip being written, frame by frame.
pub struct ClipWriter {
    path: PathBuf,
    /// Where the clip is written until it is finished (`None` once renamed into place).
    tmp: Option<TempFile>,
    size: (u32, u32),
    fps: f64,
    frames: u64,
    /// `None` once finished.
    sink: Option<Sink>,
    /// The last GIF frame, to write what did not change as transparent.
    previous: Option<Vec<u8>>,
    /// The GIF's palette, learned from a frame and kept for the next few.
    palette: Option<Box<GifPalette>>,
}

impl ClipWriter {
    /// Starts a clip of `size` frames at `fps` frames per second, in the format `path` names.
    pub fn create(path: &Path, size: (u32, u32), fps: f64) -> Result<Self, ClipError> {
        let fail = |why: String| ClipError::Write {
            path: path.to_owned(),
            why,
        };
        let format = ClipFormat::of(path).ok_or_else(|| fail("not a .gif or .mp4".into()))?;
        let tmp = TempFile::beside(path, &format!(".{}", extension(format)))
            .map_err(|e| fail(e.to_string()))?;
        let sink = match format {
            ClipFormat::Gif => {
                let file = std::fs::File::create(tmp.path()).map_err(|e| fail(e.to_string()))?;
                let (w, h) = (size.0 as u16, size.1 as u16);
                let mut enc = gif::Encoder::new(BufWriter::new(file), w, h, &[])
                    .map_err(|e| fail(e.to_string()))?;
                enc.set_repeat(gif::Repeat::Infinite)
                    .map_err(|e| fail(e.to_string()))?;
                Sink::Gif(enc)
            }
            ClipFormat::Mp4 => ffmpeg(path, tmp.path(), size, fps)?,
        };
        Ok(ClipWriter {
            path: path.to_owned(),
            tmp: Some(tmp),
            size,
            fps,
            frames: 0,
            sink: Some(sink),
            previous: None,
            palette: None,
        })
    }

    /// Appends one frame: `width × height × 4` RGBA bytes of the clip's size.
    pub fn write_frame(&mut self, rgba: &[u8]) -> Result<(), ClipError> {
        self.write_frame_for(rgba, 1.0 / self.fps)
    }

    /// Appends one frame shown for `duration_s`: a GIF frame's own delay (in its 10 ms units),
    /// an MP4's frame repeated to fill that time at the clip's rate. The app's recorder gives
    /// each frame the wall time until the next, so its clip plays at the speed it was watched
    /// however fast the window drew.
    pub fn write_frame_for(&mut self, rgba: &[u8], duration_s: f64) -> Result<(), ClipError> {
        let (w, h) = self.size;
        if rgba.len() != (w * h * 4) as usize {
            return Err(self.fail(format!(
                "a frame of {} bytes is not {w}x{h} RGBA",
                rgba.len()
            )));
        }
        let written = match &mut self.sink {
            None => Err("the clip is finished".to_owned()),
            Some(Sink::Gif(enc)) => {
                let palette = match self.palette.take() {
                    Some(p) if !p.spent() => self.palette.insert(p),
                    _ => self.palette.insert(Box::new(GifPalette::learn(rgba))),
                };
                // Pixels that did not change are written transparent over the last frame, which
                // the GIF's compression turns into almost nothing (a still panel costs no bytes).
                let previous = self.previous.as_deref();
                let unchanged = |i: usize| {
                    previous.is_some_and(|p| p[4 * i..4 * i + 3] == rgba[4 * i..4 * i + 3])
                };
                let frame = gif::Frame {
                    width: w as u16,
                    height: h as u16,
                    buffer: palette.indices(rgba, unchanged).into(),
                    palette: Some(palette.rgb().to_vec()),
                    transparent: Some(TRANSPARENT_INDEX),
                    delay: (100.0 * duration_s).round().clamp(1.0, 65535.0) as u16,
                    dispose: gif::DisposalMethod::Keep,
                    ..gif::Frame::default()
                };
                self.previous = Some(rgba.to_vec());
                enc.write_frame(&frame).map_err(|e| e.to_string())
            }
            Some(Sink::Ffmpeg(_, stdin)) => {
                let repeats = (duration_s * self.fps).round().max(1.0) as usize;
                (0..repeats)
                    .try_for_each(|_| stdin.write_all(rgba))
                    .map_err(|e| e.to_string())
            }
        };
        written.map_err(|why| self.fail(why))?;
        self.frames += 1;
        Ok(())
    }

    /// Finishes the clip and moves it into place; returns the number of frames.
    pub fn finish(mut self) -> Result<u64, ClipError> {
        let path = self.path.clone();
        let fail = |why: String| ClipError::Write {
            path: path.clone(),
            why,
        };
        match self.sink.take() {
            None => return Err(fail("the clip is finished".into())),
            Some(Sink::Gif(enc)) => {
                let mut out = enc.into_inner().map_err(|e| fail(e.to_string()))?;
                out.flush().map_err(|e| fail(e.to_string()))?;
            }
            Some(Sink::Ffmpeg(child, stdin)) => {
                drop(stdin.into_inner().map_err(|e| fail(e.to_string()))?);
                let out = child.wait_with_output().map_err(|e| fail(e.to_string()))?;
                if !out.status.success() {
                    let err = String::from_utf8_lossy(&out.stderr);
                    let last = err.lines().last().unwrap_or("no message").to_owned();
                    return Err(fail(format!("ffmpeg failed ({}): {last}", out.status)));
                }
                // ffmpeg can exit 0 with a file it could not finish (a full disk cuts its index,
                // the `moov` box): check the file is a whole MP4 before it is put in place.
                if let Some(tmp) = &self.tmp {
                    mp4_is_whole(tmp.path(), &path)?;
                }
            }
        }
        let tmp = self
            .tmp
            .take()
            .ok_or_else(|| fail("the clip is finished".into()))?;
        tmp.commit().map_err(|e| fail(e.to_string()))?;
        Ok(self.frames)
    }

    fn fail(&self, why: String) -> ClipError {
        ClipError::Write {
            path: self.path.clone(),
            why,
        }
    }
}

impl Drop for ClipWriter {
    fn drop(&mut self) {
        // Finished clips were renamed away; an abandoned one leaves nothing behind (its
        // `TempFile` removes itself once ffmpeg has stopped writing to it).
        if let Some(Sink::Ffmpeg(child, _)) = &mut self.sink {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

fn extension(format: ClipFormat) -> &'static str {
    match format {
        ClipFormat::Gif => "gif",
        ClipFormat::Mp4 => "mp4",
    }
}

/// ffmpeg reading raw RGBA frames on stdin, writing H.264 (yuv420p, even sides) to `tmp`.
fn ffmpeg(path: &Path, tmp: &Path, size: (u32, u32), fps: f64) -> Result<Sink, ClipError> {
    let mut child = Command::new("ffmpeg")
        .args(["-hide_banner", "-loglevel", "error", "-y"])
        .args(["-f", "rawvideo", "-pix_fmt", "rgba"])
        .args(["-s", &format!("{}x{}", size.0, size.1)])
        .args(["-r", &format!("{fps}"), "-i", "-"])
        .args(["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"])
        .args(["-c:v", "libx264", "-pix_fmt", "yuv420p", "-f", "mp4"])
        .arg(tmp)
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| ClipError::NoFfmpeg {
            path: path.to_owned(),
            why: e.to_string(),
        })?;
    let stdin = child.stdin.take().ok_or_else(|| ClipError::Write {
        path: path.to_owned(),
        why: "ffmpeg's input could not be opened".into(),
    })?;
    Ok(Sink::Ffmpeg(child, BufWriter::new(stdin)))
}

/// Whether the MP4 at `path` (the clip `clip` being finished) is whole: top-level boxes that
/// tile the file exactly, its index (`moov`) among them. Else why not, naming `clip`.
fn mp4_is_whole(path: &Path, clip: &Path) -> Result<(), ClipError> {
    let fail = |why: String| ClipError::Write {
        path: clip.to_owned(),
        why,
    };
    let bytes = std::fs::read(path).map_err(|e| fail(e.to_string()))?;
    let mut at = 0usize;
    let mut index = false;
    while at < bytes.len() {
        let header = bytes
            .get(at..at + 8)
            .ok_or_else(|| fail(format!("the MP4 ends inside a box header at byte {at}")))?;
        let size32 = u32::from_be_bytes([header[0], header[1], header[2], header[3]]);
        let size = match size32 {
            0 => bytes.len() - at,
            1 => bytes
                .get(at + 8..at + 16)
                .map(|b| u64::from_be_bytes(b.try_into().unwrap_or([0; 8])) as usize)
                .ok_or_else(|| fail(format!("the MP4 ends inside a box header at byte {at}")))?,
            n => n as usize,
        };
        if size < 8 || at + size > bytes.len() {
            return Err(fail(format!(
                "the MP4 is cut short: a box at byte {at} needs {size} bytes, {} are there \
                 (a full disk?)",
                bytes.len() - at
            )));
        }
        index |= &header[4..8] == b"moov";
        at += size;
    }
    if index {
        Ok(())
    } else {
        Err(fail(
            "the MP4 has no index (moov box): ffmpeg could not finish it (a full disk?)".into(),
        ))
    }
}
