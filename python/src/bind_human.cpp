// The anthropometric human model (de Leva 1996), its postures and contact points.
#include <mcmotion/human/human_model.hpp>

#include "common.hpp"

namespace mcmotion::python {

namespace {
const char* sex_name(human::Sex s) { return s == human::Sex::Male ? "male" : "female"; }

py::dict segment_dict(const std::array<double, human::kSegmentCount>& v, human::Sex sex) {
  py::dict d;
  for (int s = 0; s < human::kSegmentCount; ++s) d[human::de_leva_table(sex)[s].name] = v[s];
  return d;
}
}  // namespace

void bind_human(py::module_& m) {
  py::module_ h = submodule(m, "human", "The whole-body human model of the paper (Table II-A) from de Leva (1996)");

  py::class_<human::HumanModel>(h, "HumanModel", "A built human model with what was used to build it")
      .def_readonly("model", &human::HumanModel::model)
      .def_property_readonly("subject",
                             [](const human::HumanModel& hm) {
                               py::dict d;
                               d["mass"] = hm.subject.mass;
                               d["height"] = hm.subject.height;
                               d["sex"] = sex_name(hm.subject.sex);
                               d["length_override"] = hm.subject.length_override;
                               d["mass_override"] = hm.subject.mass_override;
                               d["effort_override"] = hm.subject.effort_override;
                               return d;
                             })
      .def_property_readonly(
          "segment_lengths", [](const human::HumanModel& hm) { return segment_dict(hm.length, hm.subject.sex); },
          "segment name -> length (m), one side")
      .def_property_readonly(
          "segment_masses", [](const human::HumanModel& hm) { return segment_dict(hm.mass, hm.subject.sex); },
          "segment name -> mass (kg), one side")
      .def_readonly("standing", &human::HumanModel::standing, "standing posture q (nv,)")
      .def_readonly("sitting", &human::HumanModel::sitting, "sitting posture q (nv,)")
      .def_readonly("ankle_height", &human::HumanModel::ankle_height,
                    "m, ankle joint centres above the floor, standing")
      .def_readonly("hip_height", &human::HumanModel::hip_height, "m, hip joint centres above the floor, standing")
      .def_readonly("seat_height", &human::HumanModel::seat_height, "m, the seat frame in the sitting posture");

  h.def(
      "build_model",
      [](double mass, double height, const std::string& sex, bool lock_head, const std::map<std::string, double>& lo,
         const std::map<std::string, double>& mo, const std::map<std::string, double>& eo) {
        human::Subject s;
        s.mass = mass;
        s.height = height;
        s.sex = sex_from(sex);
        s.length_override = lo;
        s.mass_override = mo;
        s.effort_override = eo;
        human::BuildOptions o;
        o.lock_head = lock_head;
        return human::build_model(s, o);
      },
      py::arg("mass") = 75.0, py::arg("height") = 1.75, py::arg("sex") = "male", py::kw_only(),
      py::arg("lock_head") = false, py::arg("length_override") = std::map<std::string, double>{},
      py::arg("mass_override") = std::map<std::string, double>{},
      py::arg("effort_override") = std::map<std::string, double>{},
      "The human model for a subject of `mass` (kg, at most 1000) and `height` (m, at most 3), sex \"male\" or "
      "\"female\": segment lengths, masses and inertias scaled from de Leva's Table 4; joints of Table II-A; "
      "contact frames l_/r_sole, l_/r_palm (with corner frames), seat, head_top. Overrides: segment name -> "
      "length (m) or mass (kg); coordinate name -> torque limit (N m). lock_head welds the neck at zero.");
  h.def("mirror_configuration", &human::mirror_configuration, py::arg("model"), py::arg("q"),
        "q mirrored through the sagittal plane (left <-> right); the same map applies to v, a and tau.");
  h.def("sole_corners", &human::sole_corners, py::arg("human"), py::arg("side"), py::arg("mu"), py::arg("alpha") = 1.0,
        "The four sole corners of a foot (side \"l_\" or \"r_\") as ContactPoints in its sole frame.");
  h.def("palm_corners", &human::palm_corners, py::arg("human"), py::arg("side"), py::arg("mu"), py::arg("alpha") = 1.0,
        "The four corners of a palm's load-bearing patch as ContactPoints in its palm frame.");
  h.def(
      "de_leva_table",
      [](const std::string& sex) {
        py::list rows;
        for (const auto& p : human::de_leva_table(sex_from(sex))) {
          py::dict r;
          r["name"] = p.name;
          r["mass_percent"] = p.mass_percent;
          r["com_percent"] = p.com_percent;
          r["r_sagittal"] = p.r_sagittal;
          r["r_transverse"] = p.r_transverse;
          r["r_longitudinal"] = p.r_longitudinal;
          r["length_mm"] = p.length_mm;
          rows.append(r);
        }
        return rows;
      },
      py::arg("sex"),
      "de Leva (1996) Table 4 for one sex: per segment, mass (% body mass), centre of mass (% length from the "
      "proximal end), radii of gyration (% length) and the reference subject's length (mm).");
  h.def(
      "reference_subject",
      [](const std::string& sex) {
        const auto r = human::reference_subject(sex_from(sex));
        py::dict d;
        d["mass"] = r.mass_kg;
        d["height"] = r.height_m;
        return d;
      },
      py::arg("sex"), "de Leva's reference subject: mass (kg) and height (m)");
  h.attr("contact_frames") = std::vector<std::string>{"l_sole", "r_sole", "l_palm", "r_palm", "seat"};
}

}  // namespace mcmotion::python
