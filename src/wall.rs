//! A wall-clock budget: the one clock the library's work reads, and only to stop it (a settle
//! past `settle.max_wall` or `--max-wall`), never to compute with.

use std::time::Instant;

/// A budget of wall time, started when made.
#[derive(Debug, Clone, Copy)]
pub struct WallBudget {
    started: Instant,
    max_s: f64,
}

impl WallBudget {
    /// `max_s` seconds from now.
    pub fn start(max_s: f64) -> WallBudget {
        WallBudget {
            started: Instant::now(),
            max_s,
        }
    }

    /// Wall time since the start (s).
    pub fn elapsed_s(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// Whether time is left: the callback a settle's progress takes to go on.
    pub fn left(&self) -> bool {
        self.elapsed_s() <= self.max_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_budget_is_left_until_it_has_passed() {
        assert!(WallBudget::start(60.0).left());
        let spent = WallBudget::start(0.0);
        std::thread::sleep(std::time::Duration::from_millis(2));
        assert!(!spent.left() && spent.elapsed_s() >= 0.002);
    }
}
