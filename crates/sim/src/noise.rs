//! Seeded Gaussian sensor noise: SplitMix64 for uniform bits, Box–Muller for normal deviates.
//! The same seed gives the same sequence on every machine (integer arithmetic and IEEE-754
//! `ln`, `sqrt`, `cos`, `sin`), so a noisy run is reproducible; nothing is allocated per sample.

/// Standard deviations of the noise added to the measured q and q̇, and the seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseLevel {
    /// Standard deviation on every joint position, rad (or m).
    pub position: f64,
    /// Standard deviation on every joint velocity, rad/s (or m/s).
    pub velocity: f64,
    /// Seed of the generator.
    pub seed: u64,
}

/// A reproducible source of standard normal deviates.
#[derive(Clone, Debug)]
pub struct Gaussian {
    state: u64,
    spare: Option<f64>,
}

impl Gaussian {
    /// A generator started from `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            state: seed,
            spare: None,
        }
    }

    /// SplitMix64 (Steele, Lea & Flood 2014): a 64-bit counter through a bijective mixer.
    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1]: the top 53 bits, shifted off zero so that `ln` is finite.
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// One standard normal deviate (Box–Muller: two uniforms give two independent normals;
    /// the second is kept for the next call).
    pub fn sample(&mut self) -> f64 {
        if let Some(x) = self.spare.take() {
            return x;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let radius = (-2.0 * u1.ln()).sqrt();
        let angle = std::f64::consts::TAU * u2;
        self.spare = Some(radius * angle.sin());
        radius * angle.cos()
    }
}

/// Adds noise of the given level to the true state, writing the measurement.
pub struct SensorNoise {
    level: NoiseLevel,
    gaussian: Gaussian,
}

impl SensorNoise {
    /// Noise of `level`, its generator seeded with `level.seed`.
    pub fn new(level: NoiseLevel) -> Self {
        Self {
            level,
            gaussian: Gaussian::new(level.seed),
        }
    }

    /// `q_measured = q + σ_q ξ`, `v_measured = v + σ_v ξ`, fresh ξ ~ N(0, 1) for every entry.
    pub fn measure(
        &mut self,
        q: &[f64],
        v: &[f64],
        q_measured: &mut [f64],
        v_measured: &mut [f64],
    ) {
        for (m, x) in q_measured.iter_mut().zip(q) {
            *m = x + self.level.position * self.gaussian.sample();
        }
        for (m, x) in v_measured.iter_mut().zip(v) {
            *m = x + self.level.velocity * self.gaussian.sample();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_are_those_of_a_standard_normal() {
        let mut g = Gaussian::new(42);
        let n = 200_000;
        let (mut sum, mut sq, mut quartic) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let x = g.sample();
            sum += x;
            sq += x * x;
            quartic += x * x * x * x;
        }
        let mean = sum / n as f64;
        let var = sq / n as f64 - mean * mean;
        // standard errors: 1/√n for the mean, √(2/n) for the variance, √(96/n) for E x⁴ = 3
        assert!(mean.abs() < 5.0 / (n as f64).sqrt(), "mean {mean}");
        assert!(
            (var - 1.0).abs() < 5.0 * (2.0 / n as f64).sqrt(),
            "variance {var}"
        );
        assert!((quartic / n as f64 - 3.0).abs() < 5.0 * (96.0 / n as f64).sqrt());
    }

    #[test]
    fn a_seed_gives_one_sequence() {
        let draw = |seed| {
            let mut g = Gaussian::new(seed);
            (0..8).map(|_| g.sample()).collect::<Vec<_>>()
        };
        assert_eq!(draw(7), draw(7));
        assert_ne!(draw(7), draw(8));
    }

    #[test]
    fn zero_level_measures_the_truth() {
        let mut noise = SensorNoise::new(NoiseLevel {
            position: 0.0,
            velocity: 0.0,
            seed: 1,
        });
        let (q, v) = ([0.1, -0.2], [1.0, 2.0]);
        let (mut qm, mut vm) = ([0.0; 2], [0.0; 2]);
        noise.measure(&q, &v, &mut qm, &mut vm);
        assert_eq!((qm, vm), (q, v));
    }
}
