"""Model constants: choices of this model rather than measurements, each with the reason
for its value. Materials, geometry and friction are in the other preset modules.

The plane's penalty stiffness per unit area and the string contacts' penalty scales [-]
(which multiply the stiffness the core derives for each contact), with the contact points
per string element, are the core's defaults (its one table of
defaults and ranges, crates/fe-core/src/options.rs), read here so they exist once.
"""

from tennis.errors import core_ranges

_core_table = core_ranges()

#: ball-plane contact penalty stiffness per unit area of the ball's surface [N/m^3]
PLANE_STIFFNESS = _core_table["plane.stiffness"]["default"]
#: ball-string contact penalty scale [-]
BALL_STRING_PENALTY_SCALE = _core_table["ball_string.penalty_scale"]["default"]
#: string-string contact penalty scale [-]
STRING_PENALTY_SCALE = _core_table["string_contact.penalty_scale"]["default"]
#: contact points per cable element against the ball's faces [-] (crates/fe-core/src/contact/ball_string/face.rs)
POINTS_PER_ELEMENT = int(_core_table["ball_string.points_per_element"]["default"])

#: gap between the ball and the surface when a surface shot starts [m]
SURFACE_LAUNCH_GAP = 5e-5
#: gap between the ball and the highest string when a racket shot starts [m]
RACKET_LAUNCH_GAP = 2e-4
