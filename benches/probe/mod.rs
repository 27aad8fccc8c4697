//! What the core delivers right now: its clock and how many independent instructions it
//! issues a cycle, measured beside a step timing so that a reader can tell a slow step
//! from a slow machine.
//!
//! This VM's core is shared with another tenant in spells (README "Speed": the same step
//! binary ran 0.227 µs in quiet spells and 0.33–0.43 µs in slow ones), and perf has no
//! hardware counters here. Four fixed instruction streams, each timed by the wall clock
//! and converted to cycles by the first:
//! * `chain`: 100 dependent `mulsd` (Zen 3's 3-cycle latency gives the clock);
//! * `int`: 100 independent `add`s over ten registers (Zen 3 has four integer ALUs);
//! * `fp`: ten independent chains of packed multiplies and adds (two multiply and two
//!   add pipes);
//! * `mixed`: four integer adds and two packed FP operations in every six (the
//!   dispatch width is six).
//!
//! A tenant on the sibling hardware thread takes issue slots, not latency: in a slow
//! spell the chain's clock stays near 3 GHz (2.98 → 2.91 GHz, medians of 2026-12-25) while
//! `int` drops from ≈ 3.95 to ≈ 2.5 a cycle.
//! Only x86-64 has the kernels; elsewhere the probe reports nothing.

use std::time::Instant;

/// Instructions per cycle of each stream, and the clock the chain implies.
#[derive(Debug, Clone, Copy)]
pub struct CoreState {
    pub clock_ghz: f64,
    pub int_per_cycle: f64,
    pub fp_per_cycle: f64,
    pub mixed_per_cycle: f64,
}

impl std::fmt::Display for CoreState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "core: clock {:.2} GHz (mulsd chain), independent int adds {:.2}/cycle (4 at most), \
             packed mul+add {:.2}/cycle (4 at most), int+fp mix {:.2}/cycle (6 at most)",
            self.clock_ghz, self.int_per_cycle, self.fp_per_cycle, self.mixed_per_cycle
        )
    }
}

/// Iterations of each stream (100–120 instructions each): about 20 ms a stream.
const ITERATIONS: u64 = 200_000;

/// Repetitions; the fastest of each stream is kept (the least disturbed).
const REPETITIONS: usize = 5;

/// Seconds a stream takes, the best of `REPETITIONS`.
fn best_seconds(kernel: fn(u64)) -> f64 {
    (0..REPETITIONS)
        .map(|_| {
            let start = Instant::now();
            kernel(ITERATIONS);
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The core's state now, or None off x86-64.
pub fn core_state() -> Option<CoreState> {
    let kernels = kernels::ALL?;
    let chain = best_seconds(kernels[0]);
    // 100 multiplies of 3 cycles each an iteration.
    let cycle = chain / (ITERATIONS as f64 * 300.0);
    let per_cycle = |kernel: fn(u64), instructions: f64| {
        ITERATIONS as f64 * instructions / (best_seconds(kernel) / cycle)
    };
    Some(CoreState {
        clock_ghz: 1e-9 / cycle,
        int_per_cycle: per_cycle(kernels[1], 100.0),
        fp_per_cycle: per_cycle(kernels[2], 100.0),
        mixed_per_cycle: per_cycle(kernels[3], 120.0),
    })
}

#[cfg(target_arch = "x86_64")]
mod kernels {
    use std::arch::asm;

    /// chain, int, fp, mixed.
    pub const ALL: Option<[fn(u64); 4]> = Some([chain, int, fp, mixed]);

    /// Repeats an instruction group ten times (the groups are 10 or 12 instructions).
    macro_rules! ten {
        ($($s:tt)+) => {
            concat!($($s)+, $($s)+, $($s)+, $($s)+, $($s)+, $($s)+, $($s)+, $($s)+, $($s)+, $($s)+)
        };
    }

    fn chain(n: u64) {
        // Carried from one iteration to the next, so that the chain is unbroken (a fresh
        // 1.0 each time would let iterations overlap and read as a faster clock).
        let mut x = 1.0f64;
        for _ in 0..n {
            // SAFETY: register arithmetic only; the clobbered register is declared. The operands
            // start at 1.0, so no stream meets a denormal or slower special value.
            unsafe {
                asm!(
                    ten!(ten!("mulsd xmm0, xmm0\n")),
                    inout("xmm0") x,
                    options(nomem, nostack)
                );
            }
        }
        std::hint::black_box(x);
    }

    fn int(n: u64) {
        for _ in 0..n {
            // SAFETY: register arithmetic only; every clobbered register is declared.
            unsafe {
                asm!(
                    ten!("add {0}, 1\nadd {1}, 1\nadd {2}, 1\nadd {3}, 1\nadd {4}, 1\nadd {5}, 1\nadd {6}, 1\nadd {7}, 1\nadd {8}, 1\nadd {9}, 1\n"),
                    out(reg) _, out(reg) _, out(reg) _, out(reg) _, out(reg) _,
                    out(reg) _, out(reg) _, out(reg) _, out(reg) _, out(reg) _,
                    options(nomem, nostack)
                );
            }
        }
    }

    fn fp(n: u64) {
        for _ in 0..n {
            // SAFETY: register arithmetic only; every clobbered register is declared.
            unsafe {
                asm!(
                    ten!("mulpd xmm0, xmm10\naddpd xmm1, xmm10\nmulpd xmm2, xmm10\naddpd xmm3, xmm10\nmulpd xmm4, xmm10\naddpd xmm5, xmm10\nmulpd xmm6, xmm10\naddpd xmm7, xmm10\nmulpd xmm8, xmm10\naddpd xmm9, xmm10\n"),
                    inout("xmm0") 1.0f64 => _, inout("xmm1") 1.0f64 => _, inout("xmm2") 1.0f64 => _, inout("xmm3") 1.0f64 => _, inout("xmm4") 1.0f64 => _,
                    inout("xmm5") 1.0f64 => _, inout("xmm6") 1.0f64 => _, inout("xmm7") 1.0f64 => _, inout("xmm8") 1.0f64 => _, inout("xmm9") 1.0f64 => _,
                    inout("xmm10") 1.0f64 => _,
                    options(nomem, nostack)
                );
            }
        }
    }

    fn mixed(n: u64) {
        for _ in 0..n {
            // SAFETY: register arithmetic only; every clobbered register is declared.
            unsafe {
                asm!(
                    ten!("add {0}, 1\naddpd xmm0, xmm8\nadd {1}, 1\nmulpd xmm1, xmm8\nadd {2}, 1\nadd {3}, 1\nadd {4}, 1\naddpd xmm2, xmm8\nadd {5}, 1\nmulpd xmm3, xmm8\nadd {6}, 1\nadd {7}, 1\n"),
                    out(reg) _, out(reg) _, out(reg) _, out(reg) _,
                    out(reg) _, out(reg) _, out(reg) _, out(reg) _,
                    inout("xmm0") 1.0f64 => _, inout("xmm1") 1.0f64 => _, inout("xmm2") 1.0f64 => _, inout("xmm3") 1.0f64 => _, inout("xmm8") 1.0f64 => _,
                    options(nomem, nostack)
                );
            }
        }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod kernels {
    pub const ALL: Option<[fn(u64); 4]> = None;
}
