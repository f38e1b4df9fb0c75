#pragma once
// The key=value specifications of the radiotherapy options:
//   --beam "gantry=G,collimator=C,couch=T,iso=x,y,z,jaws=x1,x2,y1,y2[,sad=S][,color=#RRGGBB]
//           [,name=N][,position=HFS][,surface=on|off][,highlight=on|off][,opacity=A][,tint=S]"
//   --sphere "center=x,y,z,radius=r[,color=#RRGGBB][,opacity=a]"
//   --beam-style "[BEAM:]color=#RRGGBB,surface=on|off,opacity=A,highlight=on|off,tint=S"
// Values with several numbers take the comma-separated numbers after their key. Every key at most
// once, unknown keys refused; collimator and couch default to 0, sad to 1000 mm. Errors name the
// key and the value ("jaws: expected 4 numbers x1,x2,y1,y2, got 3").
#include <string>
#include <utility>

#include "scene/result.h"
#include "scene/scene_request.h"

namespace rvx {

// `number` becomes the beam's number (its place among the --beam options).
Result<ManualBeam> parse_beam_spec(const std::string& spec, int number);
Result<TargetSphere> parse_sphere_spec(const std::string& spec);
// The beam named before a ':' (empty: every beam) and the style.
Result<std::pair<std::string, BeamStyle>> parse_beam_style(const std::string& spec);

}  // namespace rvx
