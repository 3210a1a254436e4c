//! The built-in scenes, embedded from `scenes/*.toml`.

/// `(name, TOML text)` of every built-in scene.
pub const BUILTIN: &[(&str, &str)] = &[
    ("seed-1", include_str!("../scenes/seed-1.toml")),
    ("seed-2", include_str!("../scenes/seed-2.toml")),
    ("seed-3", include_str!("../scenes/seed-3.toml")),
    (
        "seed-1-gravity-down",
        include_str!("../scenes/seed-1-gravity-down.toml"),
    ),
    (
        "seed-1-gravity-strong",
        include_str!("../scenes/seed-1-gravity-strong.toml"),
    ),
    (
        "seed-1-gravity-sideways",
        include_str!("../scenes/seed-1-gravity-sideways.toml"),
    ),
    (
        "seed-1-gravity-diagonal",
        include_str!("../scenes/seed-1-gravity-diagonal.toml"),
    ),
    ("dam-break-2d", include_str!("../scenes/dam-break-2d.toml")),
    (
        "hydrostatic-2d",
        include_str!("../scenes/hydrostatic-2d.toml"),
    ),
    (
        "hydrostatic-3d",
        include_str!("../scenes/hydrostatic-3d.toml"),
    ),
    ("bowl-3d", include_str!("../scenes/bowl-3d.toml")),
    ("dam-break-3d", include_str!("../scenes/dam-break-3d.toml")),
    ("seed-40k", include_str!("../scenes/seed-40k.toml")),
];

/// The TOML text of built-in scene `name`.
///
/// # Example
/// ```
/// let text = sph::scenes::builtin("seed-2").unwrap();
/// let scene = sph::core::scene::Scene::from_toml_str(text).unwrap();
/// assert_eq!(scene.particle_count(), 225);
/// ```
#[must_use]
pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The names of every built-in scene, in order.
pub fn names() -> impl Iterator<Item = &'static str> {
    BUILTIN.iter().map(|(n, _)| *n)
}
