//! The fuzz input as a stream of decisions: every read takes bytes from the front and gives
//! zeros once the input is used up, so any byte string is a valid program.

/// Reals that find edge cases: zeros, the grid step, limits, non-finite values.
pub const INTERESTING_REALS: [f64; 24] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.005,
    0.0025,
    0.5,
    0.8,
    1e-9,
    -1e-9,
    1e-300,
    5e-324,
    1e6,
    -1e6,
    1e20,
    1e300,
    -1e308,
    f64::MAX,
    f64::MIN_POSITIVE,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    4294967296.0,
    3600.0,
];

/// A cursor over the fuzz input.
pub struct Input<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Input<'a> {
    /// Read decisions from `data`.
    pub fn new(data: &'a [u8]) -> Input<'a> {
        Input { data, pos: 0 }
    }

    /// Whether every byte was read.
    pub fn is_empty(&self) -> bool {
        self.pos >= self.data.len()
    }

    /// Bytes not read yet.
    pub fn remaining(&self) -> usize {
        self.data.len().saturating_sub(self.pos)
    }

    /// One byte (0 at the end).
    pub fn byte(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    /// A little-endian u16.
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.byte(), self.byte()])
    }

    /// A little-endian u32.
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.byte(), self.byte(), self.byte(), self.byte()])
    }

    /// A little-endian u64.
    pub fn u64(&mut self) -> u64 {
        u64::from(self.u32()) | (u64::from(self.u32()) << 32)
    }

    /// A choice in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        if n <= 256 {
            usize::from(self.byte()) % n
        } else {
            usize::from(self.u16()) % n
        }
    }

    /// True one time in `n` (`n > 0`).
    pub fn one_in(&mut self, n: u8) -> bool {
        self.byte().is_multiple_of(n)
    }

    /// A coin.
    pub fn bool(&mut self) -> bool {
        self.byte() & 1 == 1
    }

    /// A real: mostly from [`INTERESTING_REALS`], else a small decimal, else raw bits.
    pub fn real(&mut self) -> f64 {
        let b = self.byte();
        match b {
            0..=119 => INTERESTING_REALS[usize::from(b) % INTERESTING_REALS.len()],
            120..=239 => f64::from(self.u16() as i16) * 10f64.powi(i32::from(b % 8) - 6),
            _ => f64::from_bits(self.u64()),
        }
    }

    /// The next `n` bytes (fewer at the end).
    pub fn take(&mut self, n: usize) -> &'a [u8] {
        let start = self.pos.min(self.data.len());
        let end = start.saturating_add(n).min(self.data.len());
        self.pos = self.pos.saturating_add(n);
        &self.data[start..end]
    }
}
