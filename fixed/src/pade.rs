//! The Padé coefficients and bounds of the scaling-and-squaring exponential
//! (Al-Mohy & Higham 2009), shared by the `const` ZOH here and the run-time
//! `expm` of `lumped-model`, so that both use one table.

/// Padé coefficients `b_0 ..= b_m` of degree 3, 5, 7, 9 and 13.
pub const B3: [f64; 4] = [120.0, 60.0, 12.0, 1.0];
pub const B5: [f64; 6] = [30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0];
pub const B7: [f64; 8] = [
    17_297_280.0,
    8_648_640.0,
    1_995_840.0,
    277_200.0,
    25_200.0,
    1512.0,
    56.0,
    1.0,
];
pub const B9: [f64; 10] = [
    17_643_225_600.0,
    8_821_612_800.0,
    2_075_673_600.0,
    302_702_400.0,
    30_270_240.0,
    2_162_160.0,
    110_880.0,
    3960.0,
    90.0,
    1.0,
];
pub const B13: [f64; 14] = [
    64_764_752_532_480_000.0,
    32_382_376_266_240_000.0,
    7_771_770_303_897_600.0,
    1_187_353_796_428_800.0,
    129_060_195_264_000.0,
    10_559_470_521_600.0,
    670_442_572_800.0,
    33_522_128_640.0,
    1_323_241_920.0,
    40_840_800.0,
    960_960.0,
    16_380.0,
    182.0,
    1.0,
];

/// Largest `‖2^-s A‖`-like bound for which the degree-`m` approximant is
/// accurate to unit roundoff in backward error (Al-Mohy & Higham 2009, Table 3.1).
pub const THETA3: f64 = 1.495_585_217_958_292e-2;
pub const THETA5: f64 = 2.539_398_330_063_23e-1;
pub const THETA7: f64 = 9.504_178_996_162_932e-1;
pub const THETA9: f64 = 2.097_847_961_257_068;
pub const THETA13: f64 = 4.25;
