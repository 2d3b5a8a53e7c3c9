//! FFT plans built once per frame size and reused, with their scratch buffers.

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::{Fft, FftPlanner};
use std::collections::HashMap;
use std::sync::Arc;

/// A cache of real and complex FFT plans, one per frame size, and the scratch they need.
///
/// Planning an FFT (choosing the algorithm, computing twiddle factors) costs far more than one
/// transform, so a plan is made the first time a length is asked for and kept. Transforms are
/// unnormalised: the forward real transform of `x[n]` is `X_k = sum_n x[n] exp(-2 pi i k n / N)`,
/// `k = 0..=N/2`, and the inverse multiplies by `N`.
pub struct FftPlans {
    real: RealFftPlanner<f64>,
    complex: FftPlanner<f64>,
    forward: HashMap<usize, Arc<dyn RealToComplex<f64>>>,
    inverse: HashMap<usize, Arc<dyn ComplexToReal<f64>>>,
    complex_forward: HashMap<usize, Arc<dyn Fft<f64>>>,
    complex_inverse: HashMap<usize, Arc<dyn Fft<f64>>>,
    scratch: Vec<Complex<f64>>,
}

impl Default for FftPlans {
    fn default() -> Self {
        Self::new()
    }
}

impl std::fmt::Debug for FftPlans {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut sizes: Vec<usize> = self.forward.keys().copied().collect();
        sizes.sort_unstable();
        f.debug_struct("FftPlans")
            .field("real_forward_sizes", &sizes)
            .finish_non_exhaustive()
    }
}

impl FftPlans {
    /// An empty cache.
    pub fn new() -> Self {
        Self {
            real: RealFftPlanner::new(),
            complex: FftPlanner::new(),
            forward: HashMap::new(),
            inverse: HashMap::new(),
            complex_forward: HashMap::new(),
            complex_inverse: HashMap::new(),
            scratch: Vec::new(),
        }
    }

    /// The forward real-to-complex plan for `len` samples (made on first use, then reused).
    pub fn forward(&mut self, len: usize) -> Arc<dyn RealToComplex<f64>> {
        let real = &mut self.real;
        Arc::clone(
            self.forward
                .entry(len)
                .or_insert_with(|| real.plan_fft_forward(len)),
        )
    }

    /// The inverse complex-to-real plan for `len` output samples.
    pub fn inverse(&mut self, len: usize) -> Arc<dyn ComplexToReal<f64>> {
        let real = &mut self.real;
        Arc::clone(
            self.inverse
                .entry(len)
                .or_insert_with(|| real.plan_fft_inverse(len)),
        )
    }

    /// Number of distinct real forward plans held (a plan is made once per size).
    pub fn forward_plan_count(&self) -> usize {
        self.forward.len()
    }

    /// Forward real FFT of `input` (length `N`, overwritten: it is used as scratch) into
    /// `output` (length `N/2 + 1`).
    ///
    /// # Panics
    ///
    /// If `output.len() != input.len() / 2 + 1`: the buffers are sized by the caller in this crate.
    pub fn rfft(&mut self, input: &mut [f64], output: &mut [Complex<f64>]) {
        let plan = self.forward(input.len());
        grow(&mut self.scratch, plan.get_scratch_len());
        let len = plan.get_scratch_len();
        plan.process_with_scratch(input, output, &mut self.scratch[..len])
            .expect("rfft buffers are sized from the plan");
    }

    /// Inverse real FFT of the one-sided spectrum `input` (length `N/2 + 1`, overwritten) into
    /// `output` (length `N`), unnormalised. The imaginary parts of the DC bin and (for even `N`)
    /// the Nyquist bin are set to zero first, as a real signal requires.
    ///
    /// # Panics
    ///
    /// If `input.len() != output.len() / 2 + 1`.
    pub fn irfft(&mut self, input: &mut [Complex<f64>], output: &mut [f64]) {
        let n = output.len();
        let plan = self.inverse(n);
        input[0].im = 0.0;
        if n.is_multiple_of(2) {
            input[n / 2].im = 0.0;
        }
        grow(&mut self.scratch, plan.get_scratch_len());
        let len = plan.get_scratch_len();
        plan.process_with_scratch(input, output, &mut self.scratch[..len])
            .expect("irfft buffers are sized from the plan");
    }

    /// In-place forward complex FFT of `buffer`.
    pub fn cfft_forward(&mut self, buffer: &mut [Complex<f64>]) {
        let complex = &mut self.complex;
        let n = buffer.len();
        let plan = Arc::clone(
            self.complex_forward
                .entry(n)
                .or_insert_with(|| complex.plan_fft_forward(n)),
        );
        grow(&mut self.scratch, plan.get_inplace_scratch_len());
        let len = plan.get_inplace_scratch_len();
        plan.process_with_scratch(buffer, &mut self.scratch[..len]);
    }

    /// In-place inverse complex FFT of `buffer`, unnormalised.
    pub fn cfft_inverse(&mut self, buffer: &mut [Complex<f64>]) {
        let complex = &mut self.complex;
        let n = buffer.len();
        let plan = Arc::clone(
            self.complex_inverse
                .entry(n)
                .or_insert_with(|| complex.plan_fft_inverse(n)),
        );
        grow(&mut self.scratch, plan.get_inplace_scratch_len());
        let len = plan.get_inplace_scratch_len();
        plan.process_with_scratch(buffer, &mut self.scratch[..len]);
    }
}

fn grow(buffer: &mut Vec<Complex<f64>>, len: usize) {
    if buffer.len() < len {
        buffer.resize(len, Complex::new(0.0, 0.0));
    }
}
