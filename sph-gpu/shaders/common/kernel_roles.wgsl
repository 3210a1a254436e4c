// The kernel of each role, chosen by the scene: shader defs
// DENSITY_<KERNEL>, PRESSURE_<KERNEL> and VISCOSITY_<KERNEL> (SPIKY, POLY6,
// CUBIC_SPLINE, WENDLAND_C2, VISCOSITY), one each.
#define_import_path sph::roles

#import sph::params::params
#import sph::kernels

fn density_w(r: f32) -> f32 {
#ifdef DENSITY_SPIKY
  return kernels::spiky_w(r, params.kd);
#else ifdef DENSITY_POLY6
  return kernels::poly6_w(r, params.kd);
#else ifdef DENSITY_CUBIC_SPLINE
  return kernels::cubic_spline_w(r, params.kd);
#else ifdef DENSITY_WENDLAND_C2
  return kernels::wendland_c2_w(r, params.kd);
#endif
}

fn density_gf(r: f32) -> f32 {
#ifdef DENSITY_SPIKY
  return kernels::spiky_gf(r, params.kd);
#else ifdef DENSITY_POLY6
  return kernels::poly6_gf(r, params.kd);
#else ifdef DENSITY_CUBIC_SPLINE
  return kernels::cubic_spline_gf(r, params.kd);
#else ifdef DENSITY_WENDLAND_C2
  return kernels::wendland_c2_gf(r, params.kd);
#endif
}

fn pressure_gf(r: f32) -> f32 {
#ifdef PRESSURE_SPIKY
  return kernels::spiky_gf(r, params.kp);
#else ifdef PRESSURE_POLY6
  return kernels::poly6_gf(r, params.kp);
#else ifdef PRESSURE_CUBIC_SPLINE
  return kernels::cubic_spline_gf(r, params.kp);
#else ifdef PRESSURE_WENDLAND_C2
  return kernels::wendland_c2_gf(r, params.kp);
#endif
}

fn viscosity_lap(r: f32) -> f32 {
#ifdef VISCOSITY_VISCOSITY
  return kernels::viscosity_lap(r, params.kv);
#else ifdef VISCOSITY_POLY6
  return kernels::poly6_lap(r, params.kv);
#else ifdef VISCOSITY_CUBIC_SPLINE
  return kernels::cubic_spline_lap(r, params.kv);
#else ifdef VISCOSITY_WENDLAND_C2
  return kernels::wendland_c2_lap(r, params.kv);
#endif
}
