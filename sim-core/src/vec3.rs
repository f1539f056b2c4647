//! Small fixed-size vector and matrix types.
//!
//! The model's hot path works on 3-vectors and 3×3 rotations only, so a tiny
//! hand-written type keeps the step allocation-free and easy to inline.

use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A 3-vector in whichever frame its name says.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Vec3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Vec3 {
    pub const ZERO: Vec3 = Vec3 {
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };
    pub const X: Vec3 = Vec3 {
        x: 1.0,
        y: 0.0,
        z: 0.0,
    };
    pub const Y: Vec3 = Vec3 {
        x: 0.0,
        y: 1.0,
        z: 0.0,
    };
    pub const Z: Vec3 = Vec3 {
        x: 0.0,
        y: 0.0,
        z: 1.0,
    };

    #[inline]
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Vec3 { x, y, z }
    }
    #[inline]
    pub fn dot(self, o: Vec3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    #[inline]
    pub fn cross(self, o: Vec3) -> Vec3 {
        Vec3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    #[inline]
    pub fn norm(self) -> f64 {
        self.dot(self).sqrt()
    }
    #[inline]
    pub fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }
    #[inline]
    pub fn from_array(a: [f64; 3]) -> Self {
        Vec3::new(a[0], a[1], a[2])
    }
    #[inline]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
}

impl Add for Vec3 {
    type Output = Vec3;
    #[inline]
    fn add(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl AddAssign for Vec3 {
    #[inline]
    fn add_assign(&mut self, o: Vec3) {
        *self = *self + o;
    }
}
impl Sub for Vec3 {
    type Output = Vec3;
    #[inline]
    fn sub(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl SubAssign for Vec3 {
    #[inline]
    fn sub_assign(&mut self, o: Vec3) {
        *self = *self - o;
    }
}
impl Neg for Vec3 {
    type Output = Vec3;
    #[inline]
    fn neg(self) -> Vec3 {
        Vec3::new(-self.x, -self.y, -self.z)
    }
}
impl Mul<f64> for Vec3 {
    type Output = Vec3;
    #[inline]
    fn mul(self, s: f64) -> Vec3 {
        Vec3::new(self.x * s, self.y * s, self.z * s)
    }
}
impl Mul<Vec3> for f64 {
    type Output = Vec3;
    #[inline]
    fn mul(self, v: Vec3) -> Vec3 {
        v * self
    }
}

/// A 3×3 matrix stored by rows. Used as a direction-cosine matrix
/// `a_from_b` (it maps components in frame b to components in frame a)
/// and as an inertia tensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mat3 {
    pub r: [Vec3; 3],
}

impl Mat3 {
    pub const IDENTITY: Mat3 = Mat3 {
        r: [Vec3::X, Vec3::Y, Vec3::Z],
    };

    #[inline]
    pub fn from_rows(a: Vec3, b: Vec3, c: Vec3) -> Self {
        Mat3 { r: [a, b, c] }
    }
    /// Matrix whose columns are the given vectors.
    #[inline]
    pub fn from_cols(a: Vec3, b: Vec3, c: Vec3) -> Self {
        Mat3::from_rows(a, b, c).transpose()
    }
    #[inline]
    pub fn transpose(&self) -> Mat3 {
        let [a, b, c] = self.r;
        Mat3::from_rows(
            Vec3::new(a.x, b.x, c.x),
            Vec3::new(a.y, b.y, c.y),
            Vec3::new(a.z, b.z, c.z),
        )
    }
    #[inline]
    pub fn mul_vec(&self, v: Vec3) -> Vec3 {
        Vec3::new(self.r[0].dot(v), self.r[1].dot(v), self.r[2].dot(v))
    }
    /// `selfᵀ v` without forming the transpose.
    #[inline]
    pub fn tmul_vec(&self, v: Vec3) -> Vec3 {
        self.r[0] * v.x + self.r[1] * v.y + self.r[2] * v.z
    }
    pub fn mul_mat(&self, o: &Mat3) -> Mat3 {
        let ot = o.transpose();
        let row = |a: Vec3| Vec3::new(a.dot(ot.r[0]), a.dot(ot.r[1]), a.dot(ot.r[2]));
        Mat3::from_rows(row(self.r[0]), row(self.r[1]), row(self.r[2]))
    }
    /// Frame rotation about x by `a`: maps parent components to child
    /// components for a child frame turned by `a` (right hand) about x.
    pub fn child_from_parent_x(a: f64) -> Mat3 {
        let (s, c) = a.sin_cos();
        Mat3::from_rows(Vec3::X, Vec3::new(0.0, c, s), Vec3::new(0.0, -s, c))
    }
    /// Frame rotation about y by `a` (see [`Mat3::child_from_parent_x`]).
    pub fn child_from_parent_y(a: f64) -> Mat3 {
        let (s, c) = a.sin_cos();
        Mat3::from_rows(Vec3::new(c, 0.0, -s), Vec3::Y, Vec3::new(s, 0.0, c))
    }
    /// Frame rotation about z by `a` (see [`Mat3::child_from_parent_x`]).
    pub fn child_from_parent_z(a: f64) -> Mat3 {
        let (s, c) = a.sin_cos();
        Mat3::from_rows(Vec3::new(c, s, 0.0), Vec3::new(-s, c, 0.0), Vec3::Z)
    }
}

/// Unit quaternion `earth_from_body` (scalar first).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Quat {
    pub w: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Quat {
    /// From 3-2-1 Euler angles (yaw ψ, pitch θ, roll φ), radians.
    pub fn from_euler(phi: f64, theta: f64, psi: f64) -> Quat {
        let (sp, cp) = (0.5 * phi).sin_cos();
        let (st, ct) = (0.5 * theta).sin_cos();
        let (ss, cs) = (0.5 * psi).sin_cos();
        Quat {
            w: cp * ct * cs + sp * st * ss,
            x: sp * ct * cs - cp * st * ss,
            y: cp * st * cs + sp * ct * ss,
            z: cp * ct * ss - sp * st * cs,
        }
    }
    /// 3-2-1 Euler angles (φ, θ, ψ), radians.
    pub fn to_euler(self) -> (f64, f64, f64) {
        let Quat { w, x, y, z } = self;
        let phi = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
        let theta = (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin();
        let psi = (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z));
        (phi, theta, psi)
    }
    /// Direction-cosine matrix `earth_from_body`.
    pub fn earth_from_body(self) -> Mat3 {
        let Quat { w, x, y, z } = self;
        Mat3::from_rows(
            Vec3::new(
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ),
            Vec3::new(
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
            ),
            Vec3::new(
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ),
        )
    }
    /// Time derivative for body angular velocity `omega` (body axes).
    pub fn derivative(self, omega: Vec3) -> Quat {
        let Quat { w, x, y, z } = self;
        let (p, q, r) = (omega.x, omega.y, omega.z);
        Quat {
            w: 0.5 * (-x * p - y * q - z * r),
            x: 0.5 * (w * p + y * r - z * q),
            y: 0.5 * (w * q + z * p - x * r),
            z: 0.5 * (w * r + x * q - y * p),
        }
    }
    pub fn normalized(self) -> Quat {
        let n = (self.w * self.w + self.x * self.x + self.y * self.y + self.z * self.z).sqrt();
        Quat {
            w: self.w / n,
            x: self.x / n,
            y: self.y / n,
            z: self.z / n,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_round_trip() {
        let q = Quat::from_euler(0.3, -0.2, 1.1);
        let (a, b, c) = q.to_euler();
        assert!((a - 0.3).abs() < 1e-12 && (b + 0.2).abs() < 1e-12 && (c - 1.1).abs() < 1e-12);
    }

    #[test]
    fn pitch_up_points_nose_up() {
        // Nose up by 10°: body x axis has a negative (upward) NED z component.
        let m = Quat::from_euler(0.0, 10f64.to_radians(), 0.0).earth_from_body();
        let nose = m.mul_vec(Vec3::X);
        assert!(nose.z < -0.17 && nose.z > -0.18);
    }

    #[test]
    fn frame_rotation_about_z_is_passive() {
        // A child frame turned +90° about z sees the parent x axis along -y.
        let c = Mat3::child_from_parent_z(std::f64::consts::FRAC_PI_2);
        let v = c.mul_vec(Vec3::X);
        assert!((v.y + 1.0).abs() < 1e-12 && v.x.abs() < 1e-12);
    }
}
