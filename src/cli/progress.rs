//! Progress on stderr: a bar for a solve that runs longer than a second, a one-line status of
//! the FEA; shown only when stderr is a terminal (the FEA's stages print as plain lines when it
//! is not).

use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// The multistart's progress bar, shown only when a solve runs longer than a second and stderr
/// is a terminal.
pub struct Bar {
    start: Instant,
    bar: Option<indicatif::ProgressBar>,
    terminal: bool,
}

impl Bar {
    pub fn new() -> Bar {
        Bar { start: Instant::now(), bar: None, terminal: std::io::stderr().is_terminal() }
    }
    pub fn update(&mut self, segment: &str, done: usize, total: usize) {
        if !self.terminal || self.start.elapsed() < Duration::from_secs(1) {
            return;
        }
        let bar = self.bar.get_or_insert_with(|| {
            let b =
                indicatif::ProgressBar::with_draw_target(Some(total as u64), indicatif::ProgressDrawTarget::stderr());
            if let Ok(style) = indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} starts") {
                b.set_style(style);
            }
            b
        });
        bar.set_length(total as u64);
        bar.set_message(format!("solving {segment}"));
        bar.set_position(done as u64);
    }
    pub fn finish(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
    }
}

/// A one-line status of the FEA on stderr (a terminal), updated from any thread; on a
/// non-terminal, each new stage is printed once as a plain line.
pub struct Spinner {
    bar: Option<indicatif::ProgressBar>,
    last: std::sync::Mutex<String>,
}

impl Spinner {
    pub fn new() -> Spinner {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::with_draw_target(None, indicatif::ProgressDrawTarget::stderr());
            b.enable_steady_tick(Duration::from_millis(200));
            b
        });
        Spinner { bar, last: std::sync::Mutex::new(String::new()) }
    }
    pub fn set(&self, segment: &str, status: &str) {
        let line = format!("FEA {segment}: {status}");
        match &self.bar {
            Some(b) => b.set_message(line),
            None => {
                // Without a terminal, print stage changes only (not the running seconds).
                let stage = line.split(" (").next().unwrap_or(&line).to_string();
                let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
                if *last != stage {
                    eprintln!("{stage}");
                    *last = stage;
                }
            }
        }
    }
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
