// SPDX-License-Identifier: MIT
// The membrane–specimen contacts of a contact dump, with the force on the membrane.
#pragma once

#include <granulartriax/analysis/specimen_axis.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/io/contact_csv.hpp>
#include <granulartriax/io/snapshot_csv.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

namespace granulartriax::analysis {

/// The contacts between a membrane particle and a specimen particle, one entry per contact.
struct membrane_contacts {
  std::vector<particle_id> membrane_id;  ///< the membrane particle
  std::vector<particle_id> specimen_id;  ///< the specimen particle
  std::vector<vec3> point;               ///< contact point [m]
  std::vector<vec3> force;  ///< force on the membrane particle [N] (minus the force on the specimen)

  std::size_t membrane_membrane = 0;  ///< contacts left out: both bodies are membrane particles
  std::size_t specimen_specimen = 0;  ///< left out: neither body is a membrane particle
  std::size_t unknown_body = 0;       ///< left out: a body is not in the snapshot (a wall, say)

  [[nodiscard]] std::size_t size() const noexcept { return point.size(); }
};

/// The contacts of `contacts` between a particle of species `membrane_species` and a particle
/// of any other species of `particles` (matched by id). The dump gives the force on body id_i
/// (io/contact_csv.hpp); the force stored here is the one on the membrane particle: the dump's
/// force when id_i is the membrane particle, its opposite when id_j is. Contacts with a body
/// that the snapshot does not hold (walls, with ids of the writer's choosing) are counted in
/// unknown_body and left out. Throws config_error when the snapshot is inconsistent or holds
/// no particle of `membrane_species`.
[[nodiscard]] inline membrane_contacts select_membrane_contacts(const io::contact_dump& contacts,
                                                                const io::snapshot& particles,
                                                                std::int32_t membrane_species) {
  const std::string who = "granulartriax::analysis::select_membrane_contacts: ";
  if (particles.species.size() != particles.size())
    throw config_error(who + "inconsistent snapshot: " + std::to_string(particles.size()) + " ids but " +
                       std::to_string(particles.species.size()) + " species");
  std::unordered_map<particle_id, bool> is_membrane;
  is_membrane.reserve(particles.size());
  std::size_t membrane_count = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const bool mem = particles.species[i] == membrane_species;
    membrane_count += mem ? 1 : 0;
    is_membrane.emplace(particles.id[i], mem);
  }
  if (membrane_count == 0)
    throw config_error(who + "the snapshot has no particle of membrane species " +
                       std::to_string(membrane_species));
  membrane_contacts out;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const auto i = is_membrane.find(contacts.id_i[k]), j = is_membrane.find(contacts.id_j[k]);
    if (i == is_membrane.end() || j == is_membrane.end()) {
      ++out.unknown_body;
      continue;
    }
    if (i->second && j->second) {
      ++out.membrane_membrane;
      continue;
    }
    if (!i->second && !j->second) {
      ++out.specimen_specimen;
      continue;
    }
    out.membrane_id.push_back(i->second ? contacts.id_i[k] : contacts.id_j[k]);
    out.specimen_id.push_back(i->second ? contacts.id_j[k] : contacts.id_i[k]);
    out.point.push_back(contacts.point[k]);
    out.force.push_back(i->second ? contacts.force[k] : vec3(-contacts.force[k]));
  }
  return out;
}

/// The axis through the mean horizontal position of the particles of `species` [m] (for a
/// membrane built on a cylinder: its axis). Throws config_error when there is none.
[[nodiscard]] inline specimen_axis axis_of_species(const io::snapshot& particles, std::int32_t species) {
  real x = 0, y = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (particles.species[i] == species) {
      x += particles.position[i].x();
      y += particles.position[i].y();
      ++n;
    }
  if (n == 0)
    throw config_error("granulartriax::analysis::axis_of_species: the snapshot has no particle of species " +
                       std::to_string(species));
  return {x / static_cast<real>(n), y / static_cast<real>(n)};
}

/// The species whose particles lie, on average, farthest from the vertical axis through the
/// centre of the particles' horizontal bounding box: the membrane's, in a triaxial specimen,
/// since it wraps all the others. Throws config_error when the snapshot has fewer than two species.
[[nodiscard]] inline std::int32_t outermost_species(const io::snapshot& particles) {
  if (particles.size() == 0)
    throw config_error("granulartriax::analysis::outermost_species: the snapshot is empty");
  real x_lo = particles.position[0].x(), x_hi = x_lo, y_lo = particles.position[0].y(), y_hi = y_lo;
  for (const auto& p : particles.position) {
    x_lo = std::min(x_lo, p.x());
    x_hi = std::max(x_hi, p.x());
    y_lo = std::min(y_lo, p.y());
    y_hi = std::max(y_hi, p.y());
  }
  const specimen_axis axis{(x_lo + x_hi) / 2, (y_lo + y_hi) / 2};
  std::map<std::int32_t, std::pair<real, std::size_t>> by_species;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    auto& [sum, count] = by_species[particles.species[i]];
    sum += axis.radius(particles.position[i]);
    ++count;
  }
  if (by_species.size() < 2)
    throw config_error("granulartriax::analysis::outermost_species: the snapshot has " +
                       std::to_string(by_species.size()) +
                       " species; the membrane needs a species of its own");
  std::int32_t best = by_species.begin()->first;
  real best_mean = -1;
  for (const auto& [s, v] : by_species)
    if (const real mean = v.first / static_cast<real>(v.second); mean > best_mean) {
      best_mean = mean;
      best = s;
    }
  return best;
}

}  // namespace granulartriax::analysis
