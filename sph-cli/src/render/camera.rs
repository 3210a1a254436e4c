//! A perspective camera.

/// Looks from `eye` at `target` with y up.
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    eye: [f64; 3],
    right: [f64; 3],
    up: [f64; 3],
    forward: [f64; 3],
    focal: f64,
    cx: f64,
    cy: f64,
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt().max(1e-300);
    [a[0] / n, a[1] / n, a[2] / n]
}

impl Camera {
    /// A camera at distance along `dir` from `target` so that a sphere of
    /// `radius` around the target fills the image (`fov_deg` vertical).
    pub fn framing(
        target: [f64; 3],
        radius: f64,
        dir: [f64; 3],
        fov_deg: f64,
        width: u32,
        height: u32,
    ) -> Self {
        let d = unit(dir);
        let half = (0.5 * fov_deg.to_radians()).tan();
        let dist = radius / half * 1.05 + radius;
        let eye = [
            target[0] + d[0] * dist,
            target[1] + d[1] * dist,
            target[2] + d[2] * dist,
        ];
        let forward = unit(sub(target, eye));
        let world_up = if forward[1].abs() > 0.99 {
            [0.0, 0.0, 1.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let right = unit(cross(forward, world_up));
        let up = cross(right, forward);
        let focal = 0.5 * f64::from(height.min(width)) / half;
        Self {
            eye,
            right,
            up,
            forward,
            focal,
            cx: 0.5 * f64::from(width),
            cy: 0.5 * f64::from(height),
        }
    }

    /// Pixel position and depth of `p`, or `None` behind the camera.
    pub fn project(&self, p: [f64; 3]) -> Option<(f32, f32, f64)> {
        let v = sub(p, self.eye);
        let z = dot(v, self.forward);
        if z <= 1e-9 {
            return None;
        }
        let x = self.cx + self.focal * dot(v, self.right) / z;
        let y = self.cy - self.focal * dot(v, self.up) / z;
        Some((x as f32, y as f32, z))
    }

    /// Pixels per unit length at depth `z`.
    pub fn scale_at(&self, z: f64) -> f64 {
        self.focal / z
    }
}
