//! The app's record button: the window's frames, read back at a fixed rate, written as a clip by
//! the same [`ClipWriter`] as `quadgait capture --out run.gif`, on a thread of its own so encoding
//! never stalls the window.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::App;
use super::ui::compose::EguiFrame;
use quadgait_run::output::clip::{ClipError, ClipWriter};

/// Frames per second the app records at: smooth enough for a gait, light enough for a laptop.
pub const RECORD_FPS: f64 = 15.0;

/// Frames waiting for the encoder before the window drops frames rather than grow memory.
const QUEUE_FRAMES: usize = 8;

/// A clip being recorded.
pub struct Recorder {
    path: PathBuf,
    size: (u32, u32),
    frames: Option<SyncSender<Vec<u8>>>,
    encoder: Option<JoinHandle<Result<u64, ClipError>>>,
    next_frame: Instant,
    dropped: u64,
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

    /// Hands a frame to the encoder (dropped if it is behind).
    pub fn push(&mut self, rgba: Vec<u8>) {
        self.next_frame += Duration::from_secs_f64(1.0 / RECORD_FPS);
        if self.next_frame < Instant::now() {
            self.next_frame = Instant::now();
        }
        if let Some(tx) = &self.frames
            && tx.try_send(rgba).is_err()
        {
            self.dropped += 1;
        }
    }

    /// Stops, waits for the encoder and says what was written.
    pub fn finish(mut self) -> String {
        drop(self.frames.take());
        let result = match self.encoder.take().map(JoinHandle::join) {
            Some(Ok(r)) => r.map_err(|e| e.to_string()),
            _ => Err("the encoder stopped".into()),
        };
        match result {
            Ok(frames) => format!(
                "wrote {} ({frames} frames at {RECORD_FPS} fps{})",
                self.path.display(),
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

fn encode(mut writer: ClipWriter, frames: Receiver<Vec<u8>>) -> Result<u64, ClipError> {
    for frame in frames {
        writer.write_frame(&frame)?;
    }
    writer.finish()
}

/// The record button, in the window.
impl App {
    /// Starts recording the window to `quadgait-clip-N.gif`, or stops and writes it.
    pub(super) fn toggle_record(&mut self) {
        if let Some(r) = self.recorder.take() {
            self.ui.notices.push(r.finish());
        } else if let Some(gfx) = &self.gfx {
            let path = PathBuf::from(format!("quadgait-clip-{}.gif", self.frames));
            let size = (gfx.config.width, gfx.config.height);
            match Recorder::start(&path, size) {
                Ok(r) => {
                    self.ui
                        .notices
                        .push(format!("recording {}", path.display()));
                    self.recorder = Some(r);
                }
                Err(e) => self.ui.notices.push(format!("cannot record: {e}")),
            }
        }
        self.ui.recording = self.recorder.is_some();
    }

    /// Hands this frame to the recorder when one is due; a resized window ends the clip.
    pub(super) fn record_frame(&mut self, frame: &EguiFrame) {
        let Some(r) = &self.recorder else { return };
        if !r.due() {
            return;
        }
        if r.size() != frame.size_px {
            let msg = self.recorder.take().map(|r| r.finish()).unwrap_or_default();
            self.ui
                .notices
                .push(format!("the window changed size; {msg}"));
            self.ui.recording = false;
            return;
        }
        match self.read_frame(frame) {
            Ok(image) => {
                if let Some(r) = &mut self.recorder {
                    r.push(image.rgba);
                }
            }
            Err(e) => self.ui.notices.push(format!("recording: {e:#}")),
        }
    }
}
