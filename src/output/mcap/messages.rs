//! Typed forms of the per-frame `foxglove.*` messages, serialised straight to
//! JSON (the field names of Foxglove's schemas). The once-only scene messages
//! are built as `serde_json::Value`s in the parent module; the `shoal.*` ones
//! are declared in [`shoal`](super::shoal).

use serde::Serialize;

/// A time or duration, `{sec, nsec}`.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Time {
    pub sec: u64,
    pub nsec: u64,
}

impl Time {
    pub fn of(t_s: f64) -> Time {
        let ns = super::time_ns(t_s);
        Time {
            sec: ns / 1_000_000_000,
            nsec: ns % 1_000_000_000,
        }
    }
    pub const ZERO: Time = Time { sec: 0, nsec: 0 };
}

#[derive(Debug, Clone, Copy, Serialize)]
pub struct Vec3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Vec3 {
    /// ENU point from north and east, m.
    pub fn enu(x_m: f64, y_m: f64) -> Vec3 {
        Vec3 {
            x: y_m,
            y: x_m,
            z: 0.0,
        }
    }

    /// ENU point from north, east and depth (positive down), m: z up = -depth
    /// (`0 - depth`, so a point at the surface has z = +0, as [`Vec3::enu`]).
    pub fn enu_depth(x_m: f64, y_m: f64, z_m: f64) -> Vec3 {
        Vec3 {
            x: y_m,
            y: x_m,
            z: 0.0 - z_m,
        }
    }
}

#[derive(Debug, Clone, Copy, Serialize)]
pub struct Quat {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

impl Quat {
    pub const IDENTITY: Quat = Quat {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    };
    /// ENU orientation for heading psi (clockwise from north): yaw pi/2 - psi about z.
    pub fn heading(psi_rad: f64) -> Quat {
        let yaw = std::f64::consts::FRAC_PI_2 - psi_rad;
        Quat {
            x: 0.0,
            y: 0.0,
            z: (yaw / 2.0).sin(),
            w: (yaw / 2.0).cos(),
        }
    }

    /// ENU orientation of a body frame x forward, y to port, z up, for
    /// heading psi (clockwise from north) and pitch theta (positive nose up,
    /// the NED convention): yaw = pi/2 - psi about the map's z, then a
    /// rotation of -theta about the body's y (port; a positive rotation about
    /// it puts the nose down), `q = q_z(yaw) q_y(-theta)`:
    /// `(x, y, z, w) = (-s_z s_y, c_z s_y, s_z c_y, c_z c_y)` with
    /// `s_z = sin(yaw/2)`, `c_z = cos(yaw/2)`, `s_y = sin(-theta/2)`, `c_y = cos(theta/2)`.
    pub fn heading_pitch(psi_rad: f64, theta_rad: f64) -> Quat {
        let yaw = std::f64::consts::FRAC_PI_2 - psi_rad;
        let (sz, cz) = (yaw / 2.0).sin_cos();
        let (sy, cy) = (-theta_rad / 2.0).sin_cos();
        Quat {
            x: -sz * sy,
            y: cz * sy,
            z: sz * cy,
            w: cz * cy,
        }
    }
}

#[derive(Debug, Clone, Copy, Serialize)]
pub struct Pose {
    pub position: Vec3,
    pub orientation: Quat,
}

#[derive(Debug, Clone, Copy, Serialize)]
pub struct Color {
    pub r: f64,
    pub g: f64,
    pub b: f64,
    pub a: f64,
}

impl Color {
    pub fn rgb(c: [f64; 3], a: f64) -> Color {
        Color {
            r: c[0],
            g: c[1],
            b: c[2],
            a,
        }
    }
}

#[derive(Debug, Serialize)]
pub struct FrameTransform<'a> {
    pub timestamp: Time,
    pub parent_frame_id: &'a str,
    pub child_frame_id: &'a str,
    pub translation: Vec3,
    pub rotation: Quat,
}

#[derive(Debug, Serialize)]
pub struct FrameTransforms<'a> {
    pub transforms: &'a [FrameTransform<'a>],
}

#[derive(Debug, Serialize)]
pub struct PoseInFrame<'a> {
    pub timestamp: Time,
    pub frame_id: &'a str,
    pub pose: Pose,
}

#[derive(Debug, Serialize)]
pub struct Sphere {
    pub pose: Pose,
    pub size: Vec3,
    pub color: Color,
}

impl Sphere {
    /// A sphere at north, east and depth (positive down), m.
    pub fn at(x_m: f64, y_m: f64, z_m: f64, size: f64, color: Color) -> Sphere {
        Sphere {
            pose: Pose {
                position: Vec3::enu_depth(x_m, y_m, z_m),
                orientation: Quat::IDENTITY,
            },
            size: Vec3 {
                x: size,
                y: size,
                z: size,
            },
            color,
        }
    }
}

#[derive(Debug, Serialize)]
pub struct Line {
    #[serde(rename = "type")]
    pub kind: u8,
    pub pose: Pose,
    pub thickness: f64,
    pub scale_invariant: bool,
    pub points: Vec<Vec3>,
    pub color: Color,
    pub colors: [Color; 0],
    pub indices: [u32; 0],
}

/// A scene entity with spheres and lines; the other primitive lists are empty.
#[derive(Debug, Serialize)]
pub struct SceneEntity<'a> {
    pub timestamp: Time,
    pub frame_id: &'a str,
    pub id: String,
    pub lifetime: Time,
    pub frame_locked: bool,
    pub metadata: [u8; 0],
    pub arrows: [u8; 0],
    pub cubes: [u8; 0],
    pub spheres: Vec<Sphere>,
    pub cylinders: [u8; 0],
    pub lines: Vec<Line>,
    pub triangles: [u8; 0],
    pub texts: [u8; 0],
    pub models: [u8; 0],
}

#[derive(Debug, Serialize)]
pub struct SceneUpdate<'a> {
    pub deletions: [u8; 0],
    pub entities: Vec<SceneEntity<'a>>,
}
