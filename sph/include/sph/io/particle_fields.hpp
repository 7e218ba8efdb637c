#pragma once
/// The named fields of a ParticleSet as the output layer sees them (one place that lists them).
#include <sph/core/particle_set.hpp>
#include <sph/io/fields.hpp>

namespace sph::io {

/// Every field the set carries (ParticleKind), writable: what a checkpoint stores and restores bit-exactly.
template <int Dim>
MutableParticleBlock state_fields(ParticleSet<Dim>& p) {
  MutableParticleBlock b{p.name(), {}};
  b.fields = {mutable_view("x", p.x), mutable_view("v", p.v), mutable_view("mass", p.mass), mutable_view("rho", p.rho),
              mutable_view("pressure", p.pressure)};
  if (p.has_stress()) b.fields.push_back(mutable_view("stress", p.stress));
  b.fields.push_back(mutable_view("dvdt", p.dvdt));
  b.fields.push_back(mutable_view("drhodt", p.drhodt));
  b.fields.push_back(mutable_view("vxsph", p.vxsph));
  if (p.has_wall_fields()) {
    b.fields.push_back(mutable_view("normal", p.normal));
    b.fields.push_back(mutable_view("vbc", p.vbc));
  }
  if (p.has_stress()) b.fields.push_back(mutable_view("plastic_strain", p.plastic_strain));
  b.fields.push_back(mutable_view("id", p.id));
  return b;
}

/// The fields a snapshot shows in ParaView; `set_id` is a per-particle copy of the set's index.
template <int Dim>
ParticleBlock snapshot_fields(const ParticleSet<Dim>& p, const std::vector<std::int32_t>& set_id) {
  ParticleBlock b{p.name(), {}};
  b.fields = {view("x", p.x), view("v", p.v), view("rho", p.rho), view("pressure", p.pressure)};
  if (p.has_stress()) {  // a fluid carries no stress tensor (its stress is -p I)
    b.fields.push_back(view("stress", p.stress));
    b.fields.push_back(view("plastic_strain", p.plastic_strain));
  }
  b.fields.push_back(view("id", p.id));
  b.fields.push_back(view("set", set_id));
  return b;
}

}  // namespace sph::io
