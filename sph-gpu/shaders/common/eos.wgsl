// The equation of state (`sph_core::eos`): shader def EOS_TAIT (else
// linear) and CLAMP_NEGATIVE; its constants in `params.eos`.
#define_import_path sph::eos

#import sph::params::params

// The unclamped law.
fn law(rho: f32) -> f32 {
#ifdef EOS_TAIT
  return params.eos.x * (pow(rho / params.rest_density, params.eos.y) - 1.0);
#else
  return params.eos.x * (rho - params.rest_density);
#endif
}

fn pressure(rho: f32) -> f32 {
#ifdef CLAMP_NEGATIVE
  return max(law(rho), 0.0);
#else
  return law(rho);
#endif
}

// d rho / d p of the unclamped law.
fn drho_dp(rho: f32) -> f32 {
#ifdef EOS_TAIT
  return pow(params.rest_density / rho, params.eos.w) * params.eos.z;
#else
  return params.eos.y;
#endif
}

// rho d rho / d p at max(rho, rho0) (`Eos::hydrostatic_q`): the
// hydrostatic factor of the density diffusion, its rest value in tension.
fn hydrostatic_q(rho: f32) -> f32 {
  let r = max(rho, params.rest_density);
  return r * drho_dp(r);
}
