//! The app's record button: the window's frames, read back at a fixed rate, written as a clip by
//! the same [`ClipWriter`] as `quadgait capture --out run.gif`, on a thread of its own so encoding
//! never stalls the window.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::App;
use super::ui::compose::EguiFrame;
use crate::render::offscreen::Image;
use quadgait_run::output::clip::{ClipError, ClipWriter};

/// Frames per second the app records at, at most: smooth enough for a gait, light enough for a
/// laptop. A window that draws slower gives fewer frames, each shown for as long as it was on
/// screen, so the clip plays at the speed it was watched.
pub const RECORD_FPS: f64 = 15.0;

/// Frames waiting for the encoder before the window drops frames rather than grow memory.
const QUEUE_FRAMES: usize = 8;

/// A clip being recorded.
pub struct Recorder {
    path: PathBuf,
    size: (u32, u32),
    frames: Option<SyncSender<(Vec<u8>, f64)>>,
    encoder: Option<JoinHandle<Result<u64, ClipError>>>,
    next_frame: Instant,
    dropped: u64,
    /// The last frame read back and when: written when the next arrives, with the wall time
    /// between them as its duration.
    held: Option<(Vec<u8>, Instant)>,
    started: Instant,
    /// The simulation's speed while recording (a real-time factor), for the clip's notice.
    pub sim_speed: f64,
}

impl Recorder {
    /// Starts recording `size` frames to `path` (`.gif`, or `.mp4` with ffmpeg on PATH).
    pub fn start(path: &Path, size: (u32, u32)) -> Result<Self, ClipError> {
        let writer = ClipWriter::create(path, size, RECORD_FPS)?;
        let (tx, rx) = sync_channel(QUEUE_FRAMES);
        let encoder = std::thread::Builder::new()
            .name("quadgait-record".into())
            .spawn(move || encode(writer, rx))
            .map_err(|e| ClipError::Write {
                path: path.to_owned(),
                why: e.to_string(),
            })?;
        Ok(Recorder {
            path: path.to_owned(),
            size,
            frames: Some(tx),
            encoder: Some(encoder),
            next_frame: Instant::now(),
            dropped: 0,
            held: None,
            started: Instant::now(),
            sim_speed: 1.0,
        })
    }

    /// Whether a frame is due now (the window reads one back only then).
    pub fn due(&self) -> bool {
        Instant::now() >= self.next_frame
    }

    /// The size frames must have.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Takes a frame read back now; the one before it goes to the encoder with the wall time it
    /// was on screen (dropped if the encoder is behind).
    pub fn push(&mut self, rgba: Vec<u8>) {
        let now = Instant::now();
        self.next_frame += Duration::from_secs_f64(1.0 / RECORD_FPS);
        if self.next_frame < now {
            self.next_frame = now;
        }
        if let Some((prev, at)) = self.held.replace((rgba, now)) {
            self.send(prev, now.duration_since(at).as_secs_f64());
        }
    }

    fn send(&mut self, rgba: Vec<u8>, duration_s: f64) {
        if let Some(tx) = &self.frames
            && tx.try_send((rgba, duration_s)).is_err()
        {
            self.dropped += 1;
        }
    }

    /// Stops, waits for the encoder and says what was written, and at what speed it plays.
    pub fn finish(mut self) -> String {
        if let Some((last, at)) = self.held.take() {
            let shown_s = at.elapsed().as_secs_f64().max(1.0 / RECORD_FPS);
            self.send(last, shown_s);
        }
        drop(self.frames.take());
        let wall_s = self.started.elapsed().as_secs_f64();
        let result = match self.encoder.take().map(JoinHandle::join) {
            Some(Ok(r)) => r.map_err(|e| e.to_string()),
            _ => Err("the encoder stopped".into()),
        };
        match result {
            Ok(frames) => format!(
                "wrote {} ({frames} frames over {wall_s:.1} s, {:.1} frames/s; plays in wall-clock \
                 time: the simulation at {:.2}× real time{})",
                self.path.display(),
                frames as f64 / wall_s.max(1e-9),
                self.sim_speed,
                if self.dropped > 0 {
                    format!(", {} dropped", self.dropped)
                } else {
                    String::new()
                }
            ),
            Err(e) => format!("recording failed: {e}"),
        }
    }
}

fn encode(mut writer: ClipWriter, frames: Receiver<(Vec<u8>, f64)>) -> Result<u64, ClipError> {
    for (frame, duration_s) in frames {
        writer.write_frame_for(&frame, duration_s)?;
    }
    writer.finish()
}

/// The record button, in the window.
impl App {
    /// Starts recording the window to `quadgait-clip-N.gif`, or stops and writes it.
    pub(super) fn toggle_record(&mut self) {
        if let Some(r) = self.recorder.take() {
            self.ui.notices.push(r.finish());
        } else {
            let path = PathBuf::from(format!("quadgait-clip-{}.gif", self.frames));
            if let Err(e) = self.start_recording(&path) {
                self.ui.notices.push(format!("{e:#}"));
            }
        }
        self.ui.recording = self.recorder.is_some();
    }

    /// Starts recording the window to `path` (`--record`, or the record button).
    pub(super) fn start_recording(&mut self, path: &Path) -> anyhow::Result<()> {
        let Some(gfx) = &self.gfx else {
            anyhow::bail!("cannot record: no window");
        };
        let size = (gfx.config.width, gfx.config.height);
        let r = Recorder::start(path, size).map_err(|e| anyhow::anyhow!("cannot record: {e}"))?;
        self.ui
            .notices
            .push(format!("recording {}", path.display()));
        self.recorder = Some(r);
        self.ui.recording = true;
        Ok(())
    }

    /// Hands this frame (`shown`, as read from the surface, or else painted again offscreen)
    /// to the recorder; a resized window ends the clip.
    pub(super) fn record_frame(&mut self, frame: &EguiFrame, shown: Option<Image>) {
        let Some(r) = &self.recorder else { return };
        if r.size() != frame.size_px {
            let msg = self.recorder.take().map(|r| r.finish()).unwrap_or_default();
            self.ui
                .notices
                .push(format!("the window changed size; {msg}"));
            self.ui.recording = false;
            return;
        }
        let speed = self.ui.real_time_factor;
        match shown.map_or_else(|| self.read_frame(frame), Ok) {
            Ok(image) => {
                if let Some(r) = &mut self.recorder {
                    r.sim_speed = speed;
                    r.push(image.rgba);
                }
            }
            Err(e) => self.ui.notices.push(format!("recording: {e:#}")),
        }
    }
}
