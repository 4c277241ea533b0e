//! Progress of long work on standard error. On a terminal it is a bar. On a file or a pipe (a
//! Slurm job's log, `nohup`, CI) a bar draws nothing, so the work would show nothing until it
//! ends; there it is plain lines instead: at most one every [`LOG_EVERY`] (the first after
//! that long), and the events a caller marks as worth a line of their own (a finished trial).

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// How often a log gets a progress line.
pub const LOG_EVERY: Duration = Duration::from_secs(10);

pub enum Progress {
    Bar(ProgressBar),
    Lines(Lines),
    Off,
}

/// Plain progress lines: `[h:mm:ss] POS/LEN UNIT  MESSAGE`.
pub struct Lines {
    started: Instant,
    /// When the last line was written (`None`: none yet).
    last: Mutex<Option<Instant>>,
    len: u64,
    unit: &'static str,
    /// Whether a line estimates the time left from the rate so far (not for a search, which
    /// usually stops long before its iteration budget).
    eta: bool,
}

impl Lines {
    fn new(len: u64, unit: &'static str, eta: bool, now: Instant) -> Lines {
        Lines { started: now, last: Mutex::new(None), len, unit, eta }
    }

    /// Whether a line is due at `now` (and, if so, takes it): `LOG_EVERY` after the start
    /// or after the last line.
    fn due(&self, now: Instant) -> bool {
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        let since = last.unwrap_or(self.started);
        if now.saturating_duration_since(since) < LOG_EVERY {
            return false;
        }
        *last = Some(now);
        true
    }

    fn line(&self, pos: u64, message: &str, now: Instant) -> String {
        let hms = |s: u64| format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60);
        let elapsed = now.saturating_duration_since(self.started).as_secs_f64();
        let eta = if self.eta && pos > 0 && pos < self.len { format!(", eta {}", hms((elapsed * (self.len - pos) as f64 / pos as f64).round() as u64)) } else { String::new() };
        let tail = if message.is_empty() { String::new() } else { format!("  {message}") };
        format!("[{}] {pos}/{} {}{eta}{tail}", hms(elapsed as u64), self.len, self.unit)
    }
}

impl Progress {
    /// A bar of `len` `unit`s (`template` is the bar's indicatif template) on a terminal, lines
    /// elsewhere (with an estimate of the time left when `eta`), nothing with `quiet`.
    pub fn new(quiet: bool, len: u64, unit: &'static str, eta: bool, template: &str) -> Progress {
        if quiet {
            Progress::Off
        } else if std::io::stderr().is_terminal() {
            let b = ProgressBar::new(len);
            b.set_style(ProgressStyle::with_template(template).expect("a valid template").progress_chars("=> "));
            Progress::Bar(b)
        } else {
            Progress::Lines(Lines::new(len, unit, eta, Instant::now()))
        }
    }

    /// The work is at `pos`; `message` says more (built only when it is shown).
    pub fn update(&self, pos: u64, message: impl FnOnce() -> String) {
        match self {
            Progress::Bar(b) => {
                b.set_position(pos);
                b.set_message(message());
            }
            Progress::Lines(l) => {
                let now = Instant::now();
                if l.due(now) {
                    eprintln!("{}", l.line(pos, &message(), now));
                }
            }
            Progress::Off => {}
        }
    }

    /// [`Progress::update`], with a line in a log whether one is due or not (an event worth
    /// its own line, such as a finished trial).
    pub fn event(&self, pos: u64, message: impl FnOnce() -> String) {
        match self {
            Progress::Lines(l) => {
                let now = Instant::now();
                // The next timed line comes `LOG_EVERY` after this one.
                *l.last.lock().unwrap_or_else(|e| e.into_inner()) = Some(now);
                eprintln!("{}", l.line(pos, &message(), now));
            }
            _ => self.update(pos, message),
        }
    }

    /// A message of its own, above the bar or as a line.
    pub fn println(&self, text: &str) {
        match self {
            Progress::Bar(b) => b.println(text),
            Progress::Lines(_) => eprintln!("{text}"),
            Progress::Off => {}
        }
    }

    pub fn finish(&self) {
        if let Progress::Bar(b) = self {
            b.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_come_at_most_once_per_interval_and_the_first_after_one() {
        let t0 = Instant::now();
        let l = Lines::new(40, "trials", true, t0);
        assert!(!l.due(t0));
        assert!(!l.due(t0 + LOG_EVERY / 2));
        assert!(l.due(t0 + LOG_EVERY));
        assert!(!l.due(t0 + LOG_EVERY + LOG_EVERY / 2));
        assert!(l.due(t0 + 2 * LOG_EVERY + Duration::from_millis(1)));
    }

    #[test]
    fn a_line_says_the_elapsed_time_the_position_and_the_message() {
        let t0 = Instant::now();
        let l = Lines::new(10000, "it", false, t0);
        assert_eq!(l.line(861, "nodes 1437", t0 + Duration::from_secs(3725)), "[1:02:05] 861/10000 it  nodes 1437");
        assert_eq!(l.line(3, "", t0 + Duration::from_secs(5)), "[0:00:05] 3/10000 it");
        // With an estimate: 10 of 40 trials in 30 s leaves 90 s.
        let l = Lines::new(40, "trials", true, t0);
        assert_eq!(l.line(10, "last: slalom", t0 + Duration::from_secs(30)), "[0:00:30] 10/40 trials, eta 0:01:30  last: slalom");
        assert_eq!(l.line(40, "", t0 + Duration::from_secs(120)), "[0:02:00] 40/40 trials");
    }
}
