#ifndef DOORNAV_MAPPING_DOOR_MAPPER_H_
#define DOORNAV_MAPPING_DOOR_MAPPER_H_

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/door.h"
#include "core/laser_scan.h"
#include "core/line_extraction.h"
#include "core/occupancy_grid.h"
#include "core/pose2.h"
#include "core/run_log.h"

namespace doornav::mapping {

// Every threshold of the mapper (paper Sec. III leaves the values open; these
// are ours, see the README).
struct MapperOptions {
  double resolution_m = 0.05;
  // Inverse sensor model, log-odds per observation; clamped to +-clamp.
  double hit_log_odds = 0.85;
  double miss_log_odds = -0.6;
  double clamp_log_odds = 2.0;
  // Beyond the paper: the finished grid is a second log-odds layer fed the
  // same observations, a hit weighing what a miss does (0: hit_log_odds
  // alone, one layer). The detector's layer marks a cell once its returns
  // reach 41 % of the beams that get to it (0.6 / 1.45), which is quick to
  // see a leaf or a wall. In the finished grid a cell is occupied when its
  // returns have outnumbered the beams crossing it by one (the layer's
  // positive side is scaled by hit_log_odds / grid_hit_log_odds, so a net
  // hit reads as one hit). Registration error moves end points around the
  // corners of a wall that lies off the grid's axes (a staircase of cells)
  // into the free cells beside it: on 40 buildings turned 30 deg with pose
  // noise, 1.34 % spurious cells at the median, over 1 % in 25; with this,
  // 0.63 % and 9 (turned 10 deg: 1.01 -> 0.44 %, 20 -> 2). Door results
  // are the same; 0.1-0.4 % of the wall cells next to free space become
  // unknown.
  double grid_hit_log_odds = 0.6;
  // A return marks the cell this far beyond its end point along the beam.
  // Registration error scatters end points in front of a surface as often as
  // behind it; the cell behind the face is the surface's own.
  double mark_depth_m = 0.025;
  // Beyond the paper: in the finished grid's layer (and for Finish's hit
  // counts), that far along the surface's normal, where the returns
  // mark_normal_beams beams either side lie within mark_normal_span_m of
  // each other and the return within mark_normal_off_m of their chord (one
  // surface), else along the beam. Along the beam, a return seen at a
  // grazing angle goes hardly deeper than its end point: on a wall off the
  // grid's axes, with registration error, such returns marked the free
  // cells at the staircase's corners. On 40 worlds turned 45 deg with pose
  // noise (draws 1-3), the spurious median went from 0.45-0.60 % to
  // 0.41-0.52 %, turned 30 deg from 0.29-0.32 % to 0.22-0.31 %. The
  // detector's layer marks along the beam: marking it along the normal too
  // lost 3 doors, found 1 and made a false one in 960 maps. 0: along the
  // beam. Where the returns that many beams away span more than
  // mark_normal_span_m or leave the surface, fewer beams either side are
  // tried, down to mark_normal_min_beams: a wall seen at a grazing angle
  // spreads 3 beams' returns over more than 0.3 m (at 3 m, seen 15 deg off
  // its line: 0.3 m), and its returns marked along the beam.
  int mark_normal_beams = 3;
  int mark_normal_min_beams = 1;
  double mark_normal_span_m = 0.3;
  double mark_normal_off_m = 0.02;
  // Beyond the paper: a finished-grid cell whose returns no surface's
  // normal marked (the return's neighbours in its scan lie off its surface,
  // or beyond it: a wall glimpsed through a gap, a corner, an edge) is not
  // known to be occupied with fewer than this many of them. Such cells held
  // most of the spurious cells left on turned worlds with pose noise: on 9
  // of those maps, 51 of the 115 spurious cells were cells with a single
  // such return (and 152 of the 10,647 truly occupied ones). 1, or
  // mark_normal_beams 0 (no return has a normal then): keeps them.
  int min_surfaceless_hits = 2;
  // Returns from farther than this clear up to it and mark nothing: a small
  // heading error moves far end points by about a cell or more (0.5 deg is
  // 4 cm at 5 m, 9 cm at 10 m), which thickens walls seen at grazing angles.
  double max_mark_range_m = 5.0;
  // The finished grid drops cells that no beam ever crossed and whose hits
  // number less than this fraction of a neighbour's (stray end points behind
  // a wall); 0 keeps them.
  double stray_hit_ratio = 0.25;
  // Beyond the paper: the finished grid frees occupied cells that fewer
  // than this fraction of their beams ended in (hits over hits and
  // crossings, the counting model's reflection rate). The clamped log-odds
  // follow the last few observations: a wall face seen last from close by,
  // with a pose error of half a cell, ends occupied in front of the wall
  // though beams crossed it ten times as often as they ended there
  // (random-89 with pose noise, draw 3: 8 cells along an end wall, 1.6 %
  // spurious). On 16 noisy maps the truly occupied cells' rates were 0.36
  // or more (13,062 cells); about 100 spurious cells lay below 0.2. 0 keeps
  // them.
  double min_hit_fraction = 0.2;
  // Max-range beams clear this far, and never mark; they stop at the first
  // cell the grid holds occupied (no return is weak evidence: dark or glossy
  // surfaces return nothing, and on FR079 such beams cleared the walls of
  // rooms seen from the corridor, so 90 % of the returns inside were dynamic).
  double max_range_clear_m = 10.0;
  // Transient: the cell's occupancy probability once fell below this, with
  // all 8 neighbours below it too (registration errors near walls do not
  // make walls transient). Seen-occupied: it once rose above the other.
  double low_probability = 0.2;
  double high_probability = 0.8;
  // Proximity clustering, Eq. (1).
  double cluster_eps_m = 0.08;
  // Candidate lines, Eq. (2): point pairs farther apart than delta.
  double min_line_m = 0.3;
  // A cluster whose candidate lines differ by more than this is no line.
  // Pairs just over min_line_m apart with 2 cm of noise at each end differ
  // by up to 2 atan(0.04 / 0.3) = 0.26 rad: a leaf seen over little more
  // than leaf_min_m (through a doorway, or half of it beside the robot)
  // needs that much.
  double max_line_angle_rad = 0.3;
  int min_cluster_points = 6;
  // Beyond the paper: a dynamic line shorter than leaf_min_m is extended over
  // the same scan's other returns within this distance of its line, while
  // they follow on with gaps below extend_max_gap_m (the part of a leaf near
  // its wall lies in cells that never turn transient: their neighbourhood
  // holds the wall; a nearly closed leaf shows only its far half dynamic).
  double extend_line_distance_m = 0.03;
  double extend_max_gap_m = 0.1;
  // Potential door leaves: mean segments with length in [lambda_min, lambda_max].
  double leaf_min_m = 0.5;
  double leaf_max_m = 1.2;
  // Door extraction (Fig. 2c): line objects that rotate about a common
  // hinge. Hinge hypotheses are where the lines of two leaf observations at
  // distinguishable angles intersect, within hinge_search_m of an end of
  // each (an end, not the line's middle: the hinge-side end of a recessed
  // leaf hides behind its frame, so the ends themselves rarely meet);
  // hypotheses closer than hinge_match_m are one hinge.
  double hinge_search_m = 0.3;
  double hinge_match_m = 0.15;
  // A hypothesis only seeds its door: the observations that pass near it
  // are fitted, and they are gathered again at the fitted hinge, up to
  // hinge_refits times, until it moves less than hinge_settled_m (0: the
  // seed's alone). A piece of leaf 7 cm off the line seeded random-40's r2
  // 16 cm off the hinge with pose noise, and only the wall edges on that
  // side passed near it: hinge 9.6 cm off.
  int hinge_refits = 3;
  double hinge_settled_m = 0.005;
  // When the observations gathered at a hypothesis fit a hinge farther than
  // hinge_match_m from it, they do not meet there: no door is made from it
  // (false: the hypothesis itself is the hinge). random-139's r4 turns 0.32
  // rad, too little to tell; seen from a hypothesis 19 cm along its leaf the
  // turn looked like 0.40 rad, and it became a false door with pose noise.
  bool drop_far_fits = true;
  // An observation belongs to a hinge when its line passes this close to it;
  // a polygon edge longer than a leaf (a wall, with a closed flush door in
  // it) when it passes this close.
  double line_tolerance_m = 0.08;
  double flush_tolerance_m = 0.05;
  // An angle seen only as wall edges (a closed flush door) needs this many
  // scans: registration error makes stray dynamic lines by walls, and a
  // closed door by the robot's way is seen in many scans.
  int min_wall_edge_scans = 10;
  // Unless another angle at the hinge has at least this many dynamic views,
  // the two are never seen together (max_shared_scans), and fewer than
  // min_ever_free_cells cells along the wall edges' angle were ever seen
  // free (the grid holds a leaf there that no beam saw go): then
  // min_mode_observations scans. Stray dynamic lines by a wall are few; a
  // door that stood open for long and was seen closed only in passing is
  // not (random-417's r1, closed flush in the corridor's end wall: 5 scans
  // at the log's start, then open in 90, its closed cells hidden behind its
  // leaf; random-440's r2 turned 10 and 30 deg). (Without the test of free
  // cells, the room's face of random-414's r3, a recessed door, seen in 8
  // scans, was taken for its closed angle turned 30 deg with draw 2: hinge
  // 10 cm off.) 0: always min_wall_edge_scans.
  int few_wall_edges_min_dynamic = 10;
  // An angle seen only as wall edges places the hinge only when at least
  // this fraction of its scans had a return on the leaf's line there
  // (within wall_edge_return_distance_m of it, 0.15 m to leaf_min_m - 0.05
  // m from the hinge: ScansWithReturnsAlong); when the rest cannot place
  // it, no door. Seen from far along a wall, the polygon runs straight
  // across an open doorway: the returns of its near frame and far jamb lie
  // closer than the extractor's gap there (LineExtractionOptions::
  // gap_factor, 1 m at 10 m range), and the edge through the hinge looks
  // like a closed flush leaf, though no beam returned from the doorway. It
  // runs along the doorway's line, so it is kept as the door's angle
  // (random-414's r3, never seen closed, is found with it), but along the
  // wall's face, not its centre line: random-527's r6 (seen at -0.54..-0.41
  // rad, not detectable) and random-535's r3 (0.94..1.16), their leaves
  // seen at one angle, were hinged where the leaf's line crosses that face,
  // 7-15 cm off (3-25 scans, none with a return there). A closed leaf seen
  // only from far has few: random-514's r4, closed in 67 scans, 3 of them
  // with a return there (a first form, 10 % and the line's own cells, put
  // its hinge 8-12 cm off in 2 runs and made a false door in one). 0: off.
  double wall_edge_min_return_fraction = 0.02;
  // (A closed leaf's face lies half a board off the hinge's line.)
  double wall_edge_return_distance_m = 0.05;
  // A leaf-length polygon edge at the hinge that is a piece of a wall (the
  // wall runs on past its far end: no leaf view) counts as a wall edge
  // through the hinge. A closed flush leaf is such a piece: random-262's r3
  // stood closed in its wall's line for the log's first 23 scans, seen as
  // wall pieces and as wall edges through its hinge in 4 scans, too few
  // for an angle of wall edges (min_wall_edge_scans), and was missed; so
  // were random-252's r1 (none, draw 1). The wall behind a hinge, seen in
  // many such pieces together with the leaf, is then no angle apart from
  // it: 8 doors of 1,280 maps that took it for the closed leaf (3.1 rad
  // off) are mended, one door (random-92's r6, none) has its closed
  // heading 2.0 rad off. false: such pieces are left out.
  bool wall_pieces_as_wall_edges = true;
  // Such a piece whose line a dynamic candidate's meets at an end of each is
  // a flush hypothesis, weighed after the wall edges' (a closed leaf that
  // the grid holds between its frame and a corner is a wall piece,
  // random-417's r1, and may cross no longer wall edge there).
  bool wall_piece_flush_hypotheses = true;
  // ... when the candidate turns at most this far from the piece. The wall
  // behind any hinge meets its leaf at pi less the leaf's opening, and as a
  // hypothesis (joined with the wall edges', before the pieces' were a kind
  // of their own) it made a false door of random-470's r6 turned 45 deg
  // (draw 1: its one seen angle and the wall, 19 cm off), so a door opened past
  // 90 deg from a closed flush leaf is found from other hypotheses only.
  double wall_piece_max_turn_rad = M_PI_2;
  // Leaves at least this far apart in angle are distinguishable; at most
  // ~150 deg of rotation (the paper: 180 deg; but a leaf and the wall behind
  // its hinge meet at up to 180 deg, and a piece of that wall seen a few
  // times must not widen the range, so the bound is kept below).
  double min_angle_diff_rad = 0.35;
  double max_rotation_rad = 2.6;
  // A door's angles are each the mean heading of their views, and with pose
  // noise they can read a little closer together than the leaf stood: the
  // angles a door takes need only be min_angle_diff_rad less this apart
  // (ExtractDoors' span and reaches_apart), unless one of them is a swing's
  // farthest view (one view, not a mean: random-560's r3, seen swinging to
  // 0.16 rad, took a view at 0.343-0.349 and was found in 5 more runs, 4 of
  // them with the hinge 4-13 cm off). random-551's r2 opened 0.353 rad from
  // closed, and with draw 2 its angles read 0.3497 apart: the door was
  // missed and its open leaf left in the grid. 0: off.
  double angle_span_tolerance_rad = 0.02;
  // Observations at one hinge whose headings lie this close form one angle
  // (one "mode"); a mode of scan segments needs this many of them.
  double mode_tolerance_rad = 0.1;
  int min_mode_observations = 3;
  // A door is at one angle at a time: two angles of a door are never seen in
  // one scan. Angles seen together in more than this fraction of the scans
  // of the rarer one are two pieces of static structure (a corner, or a
  // leaf-long piece of wall between two doorways that once came with the
  // leaf's own angle in 4 of 40 scans: 0.1 took it and lost the leaf's other
  // angle; no door of 80 random worlds and the CARMEN logs needs more).
  double max_shared_scans = 0.05;
  // Beyond the paper: a static angle is seen together with a dynamic one
  // too when its cells returned hits in the scans that saw the leaf at the
  // dynamic angle: in at least this fraction of them, counted in the median
  // cell along it (0.15 m to leaf_min_m - 0.05 m out), when the dynamic
  // angle's views are at least half dynamic or the static angle was seen as
  // a wall edge through the hinge. A leaf is not at its other angle while it
  // stands at one; a wall behind its hinge is. random-435's r5 turned 10 deg
  // stood open in scans 0-28 (all views dynamic) and then closed flush, seen
  // as wall edges from scan 442 on; the wall behind its hinge, seen as edges
  // only in scans 446-519, ranked first (its cells once free more often) and
  // was taken for the closed leaf (3.14 rad off, the leaf left in the grid,
  // 2.6 % spurious), though its cells returned hits in 25 of the 28 open
  // scans. random-470's r6 turned 30 deg, never closed and seen at one
  // angle in 85 scans, 9 of them dynamic, had the wall behind its hinge (3
  // leaf views, wall edges in the rest of its 11 scans) taken for its
  // closed leaf, the hinge 10 cm off; the wall's cells held 60 of the 85
  // scans. Half, and the views half dynamic or a wall edge, not
  // max_shared_scans: at 5 % FR079 lost 4 of its 12 doors (static angles
  // of 3-6 views held 4 of 12, 5 of 25 and 7 of 137 scans of a door's
  // dynamic angle, one 47 of 54 scans of an angle with 3 dynamic views).
  // A first form counted the scans between the cell's first and last
  // return: FR079 kept 4 doors, as a door closes, opens and closes again
  // over a long log. Counting returns in the 8 cells around each cell too
  // set right random-435's r5 turned 45 deg with draw 1 (its median cell
  // held 5 of the 30 scans, the returns marking the cells beside it), but
  // FR079 kept 10 doors. 0: off.
  double held_cells_min_fraction = 0.5;
  // Angles are taken in order (the most dynamic, then the most often seen),
  // each when never seen together with one already taken. "Most often seen"
  // counts leaf views first and wall edges through the hinge only after
  // them: the wall behind the hinge is there whatever the door does. A door
  // never seen closed, with that wall seen in more scans than the leaf at
  // its second angle, took the wall instead (which then shares scans with
  // the leaf's angle): hinges 5-8 cm off and the closed heading 3.1 rad in
  // random-65, -24, -103 and -120 with pose noise. false: count every
  // observation alike.
  bool rank_by_leaf_views = true;
  // Beyond that, angles along which cells were once seen free (below
  // low_probability: the leaf stood there at another time) come before
  // those along which none was: a wall is never free. random-222's r3
  // (draw 1) stood open, then closed in its wall's line; the wall on either
  // side of its hinge came as edges through it, the wall beyond the hinge
  // in one polygon edge more (2 against 1), and was taken for the closed
  // leaf (3.14 rad off, the wall cut out and the leaf left in). Counted
  // over the cells 0.15 m to leaf_min_m - 0.05 m out, min_ever_free_cells
  // of them. (A rule that dropped such angles outright lost doors: a closed
  // leaf's cells are never free when its doorway was not seen open, as in
  // random-20.) false: leaf views only.
  bool rank_ever_free_first = true;
  int min_ever_free_cells = 2;
  // And at least this fraction of the most such cells of any angle at the
  // hinge: with pose noise a few cells of a wall go low now and then.
  // random-435's r5 (turned 30 deg, draw 1) stood open, then closed in its
  // wall's line, its doorway seen free in 4-5 of the 9 cells counted and
  // the wall behind its hinge in 2; both counted as once free, the wall
  // came first on leaf views (4 against 2) and was taken for the closed
  // leaf (3.13 rad off, 2.6 % spurious cells: the leaf left in). 0: every
  // angle with min_ever_free_cells.
  double ever_free_fraction = 0.5;
  // A door's range must reach min_angle_diff_rad over angles seen in at
  // least min_angle_views views (the first angle, and a freed line that was
  // free, held the leaf and was free again, always count): random-301's
  // false door stood at the free end of r2's leaf, its second angle one
  // dynamic line (every noise draw). 1: any angle counts.
  int min_angle_views = 2;
  // The leaf seen swinging: a door that stood at an angle until it swung
  // may be seen there in a view or two only, too few for an angle, and then
  // in one view per scan as it swings (0.2 rad per scan in our simulator:
  // 2 rad/s at 10 Hz). A run of at least swing_min_views views, in scans at
  // most swing_max_gap_scans apart, from a scan of the first angle on (or
  // back), each swing_min_step_rad to swing_max_step_rad farther from it
  // than the one before, is the leaf moving about the hinge (ExtractDoors'
  // FindSwing): its farthest view is an angle of the door when it widens
  // the range, and it counts as the door's dynamic observations. Its views
  // give no length, and only those min_angle_diff_rad or more from the
  // first angle enter the hinge fit. Held-out random-281's r2 (its open
  // angle in 2 views, its swing closed in 3) and -313's r3 (its open angle
  // never in view, its swing in 3) were missed so with every draw, and
  // random-67's r1 too. 0: off.
  int swing_min_views = 3;
  int swing_max_gap_scans = 2;
  double swing_min_step_rad = 0.05;
  double swing_max_step_rad = 0.5;
  // Two leaf-length polygon edges of a swing (scans and angles apart as
  // above, meeting at an end of each) also make a hinge hypothesis, weighed
  // after the others: held-out random-314's r1 stood at 0.52 rad, then at
  // 1.06 in cells never seen before, and no cell of it ever turned
  // transient, so no dynamic candidate met at its hinge (every draw).
  bool swing_hypotheses = true;
  // A static angle seen together with one taken before it (not the first)
  // is left out, but the taken one may be the structure and the left-out one
  // the leaf: the wall behind random-191's r1, hinged 1 m from the
  // corridor's end, is a leaf-long polygon edge seen in 111 scans, more than
  // the leaf's second angle, and became the closed angle (hinge 7 cm off).
  // When the swapped set (within the rotation bound) lines up with the wall
  // (DoorMapper::ClosedScore at its extremes or beyond them, from the
  // hypothesis, with the first angle's length) by closed_score_margin more
  // than the taken one, the two are swapped. false: the first taken stays.
  bool swap_by_closed_score = true;
  // Also an angle with dynamic observations that a static one taken before
  // it crowds out (the wall behind the hinge, seen in more leaf views):
  // random-428's r3 turned 45 deg took the wall, closed heading 3.1 rad off.
  bool swap_dynamic_by_closed_score = true;
  // A static angle taken (not the first) may be the wall behind the hinge
  // of a door never seen closed: a leaf-long pier between two doorways,
  // seen in leaf-length polygon edges that end in the next doorway. It is
  // left out when the door closed opposite it (its heading + pi, within
  // mode_tolerance_rad), beyond the other angles and within the rotation
  // bound, lines up with its wall (ClosedScore) by closed_score_margin more
  // than the angles taken do. Held-out random-429 turned 30 deg: r5 (seen at
  // 0.89 and 1.53 rad, never closed) took the pier, 2.25 rad from its first
  // angle, as its far extreme: closed heading 0.91 rad off, length 0.23 m,
  // the pier cut out of the grid; closed opposite it the door scores 14
  // against 5. The angles left must still make a door (min_angle_views);
  // without that, random-275's r5 (draw 1), seen open in 9 views and closed
  // in 40, with two views of its swing between, lost its open angle, and
  // the swing's views, one each, made the range (hinge 0.013 -> 0.027 m).
  // (Without "opposite", any static angle whose removal let the closed fit
  // reach a better heading went: random-11's r3 lost its open angle to a
  // heading into its wall, 2.06 rad beyond the closed one.) false: kept.
  bool drop_by_closed_score = true;
  // Seen-occupied cells that turned free are collected over this many scans,
  // and each group of them (Eq. 1) is lined once none has been added to it
  // for freed_settle_scans (the whole leaf, not its first 0.5 m; a group
  // elsewhere still growing does not hold it back: with pose noise cells by
  // the walls are freed all the time).
  int freed_window_scans = 30;
  int freed_settle_scans = 5;
  // Beyond the paper: transient cells keep a second log-odds of their own,
  // over the dynamic measurements in them (which do not update the grid).
  // When it rises above high_probability and later falls below
  // low_probability, the cell's mean dynamic point joins the freed set too,
  // if its dynamic hits spanned at least freed_min_held_scans scans (a leaf
  // stands still; a person walking by holds a cell for a few scans). With
  // two passes, a door first seen closed in a doorway the first pass saw
  // free is dynamic from the second pass's first scan, so its cells are
  // never seen-occupied; seen from afar, its returns lie farther apart than
  // cluster_eps_m and give no line in any one scan (random-59's r2: 4-9
  // returns per scan over 56 scans, then freed as one 0.75 m line). A first
  // angle with such a line (every cell of it dynamic but those within two
  // cells of its ends, beside the wall and the frame) needs no
  // min_dynamic_observations.
  bool dynamic_freed = true;
  int freed_min_held_scans = 10;
  // Beyond the paper: leaf-length segments of the scans' own polygons (static
  // measurements too) are leaf observations: a door that opens into a room
  // the robot had never seen gives no dynamic points at its new angle. Every
  // door still needs a dynamic candidate at one of its angles.
  bool use_scan_segments = true;
  // Beyond the paper: a scan's leaf-length polygon edge whose returns are
  // mostly dynamic is a dynamic candidate of that scan, unless one of its
  // dynamic lines already runs there. Seen at a grazing angle, a leaf's
  // returns lie farther apart than cluster_eps_m, and Eq. (1) breaks them
  // into clusters too small to line, while the polygon's adaptive
  // breakpoints keep them one edge: random-475's r2 turned 10 deg stood at
  // its first angle in 10 scans seen 14 deg off its face from 2 m (5-10
  // dynamic returns, 8 cm apart, per scan) and had no dynamic line.
  // Mostly dynamic: at least dynamic_edge_min_fraction of its returns, at
  // least dynamic_edge_min_returns of them (as Eq. 1 asks of a cluster,
  // min_cluster_points), its two end returns among them, and the beams
  // just past its ends not dynamic: a side of a larger dynamic object is no
  // board (three sides of a box-like object, 0.75-0.97 m, all dynamic,
  // around scan 800 of the Intel log, which Eq. 2 rejects as a whole, gave
  // a door at a corner edge by edge). (With pose noise, random-212's r1
  // gave 4-5-return edges over 0.5-0.8 m whose headings strayed by 0.1
  // rad, and their crossing hinged a false door 0.24 m along its leaf (the
  // floor of 6 returns removed it; the test past the ends does too);
  // random-308's closed leaf, joined in one edge with the wall's static
  // face beside it, hinged one at that wall.) Such views count as dynamic
  // views of their angle, but not for the exception of
  // min_dynamic_observations_after_long (below): two people side by side
  // in random-317's corridor gave returns within 3 cm of one 0.53 m chord
  // in two scans, a false door with the corridor's wall as the other
  // angle. 0 turns it off.
  double dynamic_edge_min_fraction = 0.5;
  int dynamic_edge_min_returns = 6;
  // A leaf-long polygon edge at a hinge is a piece of wall when the wall
  // runs on past its far end (occupied cells 0.1-0.3 m on, along the edge's
  // own line). A leaf half hidden behind its frame is seen short of its free
  // end too, and its hidden rest lies there, occupied when the leaf stood
  // long. So such an edge is still a leaf when the occupied cells stop
  // within leaf_max_m of its near end, unless a wall crosses the line where
  // they stop (a wall ending at a corner; 0.15 and 0.2 m to one side
  // occupied). random-190's r2 (0.9 m), seen open over 0.51-0.67 m in 5 of
  // its 6 views there, lost them to the wall test and was missed. false:
  // the wall test alone.
  bool hidden_leaf_rest = true;
  // Boards' thickness: an observed face is moved by half of it away from the
  // sensor, so that leaf lines run through the middle of the leaf, where its
  // hinge axis is.
  double leaf_thickness_m = 0.04;
  // A dynamic candidate lying on cells that are occupied in the grid (within
  // wall_search_cells of an occupied cell over more than this fraction of
  // its middle) is a wall seen with registration error, not a leaf: a leaf
  // that moved leaves free cells behind.
  double max_candidate_on_wall = 0.5;
  // "Within": this many cells either way. (2 took the lines of a leaf that
  // swung into cells no beam had reached, and stayed there in the grid, for
  // a wall: near the hinge its other angle is within 2 cells of it for a
  // quarter of a metre; random-431's r2, random-469's r2 and random-477's r1
  // were missed in every run.)
  int wall_search_cells = 1;
  // A dynamic view whose last wall_end_m before its far end (seen from the
  // hinge) lies on the wall, in the sense of the test above, may run on
  // past the frame into the wall: it does not make its angle's hinge fit
  // one of dynamic views only (min_dynamic_for_fit below). random-240's r1,
  // closed flush: two dynamic lines ran 0.3 m past its frame, tilted 0.06
  // rad by the wall's face, and the hinge fitted to them alone was 10.5 cm
  // off. (Such views stay views of the leaf: random-67's r1 closed into
  // cells that were free while it stood open, and its closed views' last
  // 0.15 m are static, in the grid.) 0: not tested.
  double wall_end_m = 0.25;
  // A door's first angle needs this many dynamic observations (one stray
  // dynamic line on a wall is registration error, a moved leaf is seen in
  // many scans).
  int min_dynamic_observations = 3;
  // Or min_dynamic_observations_after_long of them, when another of the
  // door's angles is seen in at least long_seen_scans scans: a door that
  // stood at one angle for long, in a room never seen before it opened (a
  // wall to the mapper), and then moved. random-68's r5: 31 scans at its
  // first angle, 2 dynamic views at its second, at the end of the log. With
  // 2 dynamic observations alone, FR079 got two doors whose other angle was
  // seen in 3 and 1 scans.
  int min_dynamic_observations_after_long = 2;
  int long_seen_scans = 10;
  // Or none, when the leaf was seen at one angle and then at another, each
  // in at least moved_min_views leaf views, the first angle's scans all
  // before the second's, and the place of one seen through (a beam crossed
  // its line 0.15 m from the hinge to 0.1 m short of its longest view there
  // and returned at least moved_seen_past_m beyond it) in at least
  // moved_seen_through_fraction of the other's scans: a wall is not seen
  // through. A leaf closed flush, then swung into a room never seen (or
  // the other way round) is static at both angles, in cells never seen
  // free: random-547's r1 (closed in 66 scans, then 0.45 rad open in 27)
  // and random-540's r3 (21 scans, then 1.55 rad open in 52) had one
  // dynamic view each and were missed (0: off).
  int moved_min_views = 10;
  double moved_seen_through_fraction = 0.5;
  double moved_seen_past_m = 0.15;
  // The hinge is fitted to every line of the door's angles; at an angle
  // whose static lines' mean direction differs from its dynamic lines' by
  // more than max_static_dynamic_angle_rad (when it has at least
  // min_dynamic_for_fit dynamic ones, not counting those that end on the
  // wall, wall_end_m), to those dynamic ones only: a polygon edge from the
  // wall face beside a closed leaf to the leaf is no leaf.
  int min_dynamic_for_fit = 2;
  double max_static_dynamic_angle_rad = 0.05;
  // Each angle's lines weigh, together, their count to this power (0: every
  // angle alike, 1: every line alike). A stray angle of 2 dynamic views
  // beyond the range (random-155's r1, its lines 6 cm off the hinge) moved
  // the hinge 5 cm when it weighed as much as the 128 and 216 views of the
  // door's two angles.
  double angle_weight_exponent = 0.5;
  // Wall edges through the hinge seen from the side of the wall the leaf
  // does not open to run along the wall's far face, a wall's thickness less
  // half a board from the hinge, and place it only when the fit without
  // them fails (singular, or farther than hinge_match_m from the
  // hypothesis). random-414's r3, recessed in its wall and seen open in the
  // room only, with the corridor's face through its hinge in 35 scans: 8 cm
  // off with them. true: every edge places it.
  bool fit_far_faces = false;
  // A door's length is read from the angles seen at least this often (a
  // piece of wall seen a few times past the hinge must not lengthen it).
  int min_length_observations = 5;
  // Per angle the length is the upper quartile of the views' far ends, or
  // the median of the longest views when they form a group: those within
  // length_group_window_m of the min_length_observations-th longest, if
  // they are at least length_group_fraction of the views (0: off). A leaf
  // half hidden in most views gives two groups, and the quartile can fall
  // between them (random-12's r2 with pose noise: 0.94 m of 1.0).
  double length_group_window_m = 0.06;
  double length_group_fraction = 0.2;
  // An angle whose far cells never turned transient (a leaf swung into
  // cells no beam had crossed before: its hits there went into the grid) has
  // dynamic views that all stop short, and static ones that go on. When at
  // least min_length_observations static views that end in free space reach
  // more than static_past_dynamic_m past the upper quartile of its dynamic
  // views' far ends, its length is at least the upper quartile of its
  // static views that end in free space (0: off). random-466's r5 (1.0 m),
  // unturned without noise: dynamic views end at 0.70 m, 12 static ones at
  // 0.84-1.00, and its length came out 0.10-0.24 m short in 14 of 16 runs
  // turned 0/10/30/45 deg with and without noise.
  double static_past_dynamic_m = 0.1;
  // ... when the min_length_observations longest of those static views lie
  // within this of each other: a few stray long views, running on into
  // other structure, do not lengthen the leaf (random-420's r2 turned 45
  // deg, draw 2: 0.76-1.21 m, which made it 0.31 m long). random-466's r5
  // turned 45 deg, draw 3: 0.97-1.07 m.
  double static_past_spread_m = 0.15;
  // An open angle's length is read only from its views that end in free
  // space (most cells 0.1-0.3 m past the far end seen free; dynamic views
  // always count): a leaf half hidden behind its frame, or cut off by the
  // view, ends in its own hidden rest or in cells never seen. An angle left
  // with fewer than min_length_observations such views gives no length, and
  // the closed angle's is used. random-190's r2: 5 of its 6 open views end
  // 0.51-0.67 m out of 0.9 m, and its length came out 0.64 m; random-82's r4
  // with pose noise (draw 2): 6 static views of a half-hidden leaf, 0.23 m
  // short. false: every view.
  bool length_from_free_ends = true;
  // Seen to its end: those cells were crossed by the view's own scan's
  // beams, seen free while the leaf stood there (a dynamic line counts
  // unless they were seen free, but not by its scan). Cells seen free only
  // before a leaf swung in hold its hidden rest: random-257's r2 (0.8 m)
  // swung open late in the log and was seen at its open angle in 5 scans,
  // 0.46-0.55 m of it each time, the cells past that free from before; its
  // length came out 0.25-0.28 m short with every noise draw. An open angle
  // none of whose views was seen to its end gives a length only after the
  // closed angle seen as a leaf (ExtractDoors' tiers). Pose error does not
  // enter: a view and its beams are of one scan. false: the grid's cells
  // at the end of the log only.
  bool free_past_in_own_scan = true;
  // When the length comes from an open angle fewer of whose views than this
  // were seen to their end, the closed angle seen as a leaf is read too (its
  // views alone, not on to the frame), and the longer length taken (0:
  // off). A leaf seen open in a few views from where its far part is
  // hidden reads short: random-515's r2 (1.0 m) turned 30 deg, its open
  // angle gave 0.56-0.72 m with draws 1-3 (draw 2: 9 views that end in
  // free space, 2 of them seen to their end); its closed angle (38 dynamic
  // views) 0.95-1.00 m. The frame search is left out here: pose noise can
  // let a few beams through the frame's first cell, and the search then
  // runs on past it (random-420's r3 (1.0 m), draw 1: 0.976 m on to 1.056).
  int closed_check_seen_to_end = 5;
  // A length read from the closed angle (no open angle seen often enough)
  // reaches on to the frame: the cells past the views' far end that were
  // ever seen free, up to closed_frame_search_m beyond it (0: off). The
  // leaf's last cells before the frame never turn transient, so its dynamic
  // views stop short (random-82's r4: 0.91 m of 1.0).
  double closed_frame_search_m = 0.15;
  // Leaves are cut out of the finished grid over their swept sector widened
  // by cut_margin_rad (out to the leaf's length plus a cell) and within
  // cut_distance_m of the leaf at either extreme. At the extreme farther
  // from closed, whose angle registration error blurs (pose noise thickens
  // a leaf that stood at one angle for long, and its line comes out a few
  // hundredths of a radian inside the outermost views), by
  // open_cut_margin_rad and open_cut_distance_m; the nearer extreme may lie
  // in the wall's line, whose cells must stay. (Measured on 40 random worlds,
  // three noise draws: worlds over 1 % spurious cells 10 -> 4 of 120, no
  // truly occupied cell cut.)
  double cut_margin_rad = 0.05;
  double cut_distance_m = 0.05;
  double open_cut_margin_rad = 0.1;
  double open_cut_distance_m = 0.075;
  // Hinges closer than this are one door (the weaker is dropped).
  double min_door_separation_m = 0.5;
  // No door's hinge lies where another door's leaf swung: within this of the
  // swept sector (its range, widened by this much at its extremes), between
  // min_door_separation_m and the leaf's length less swept_hinge_inner_m
  // from its hinge (a neighbour's hinge beyond the frame stays). Of the two,
  // the door with fewer dynamic observations is dropped. 0 turns it off.
  double swept_hinge_margin_m = 0.05;
  double swept_hinge_inner_m = 0.1;
  // Beyond the paper, for whole logs (MapAll): a first pass learns which
  // cells are ever transient; a second pass over the same log treats them as
  // transient from its first scan, so a person or a door seen in a cell
  // before that cell was first seen free is dynamic too (no trace, and a
  // door's first angle gives dynamic points rather than static ones).
  bool two_pass = true;
  // A heading beyond the observed range becomes the closed one when it lines
  // up with the wall this much better than either extreme (points behind the
  // hinge and past the free end with an occupied cell within closed_band_m
  // across the line, DoorMapper::ClosedScore).
  double closed_score_margin = 2.0;
  // DoorMapper::ClosedScore's band: a point lines up with the wall when an
  // occupied cell lies within this of it across the line. The line is the
  // leaf's middle, where its hinge axis is, and a wall seen from one side is
  // occupied only at that face, which may lie half the wall's thickness
  // away: random-34's r2 hangs 8 cm behind the corridor's face of its wall
  // (the room face is never seen), and with registered poses that wall is a
  // cell thick; at half a cell the band missed it and the closed heading
  // came out 0.22 rad off (22 doors of 640 maps: seeds 1-120, 1-40 turned
  // 30 deg and 401-440 turned 0, 10, 30, 45 deg, none and draw 1). Half a
  // cell before that: a wall straddling two rows of cells is occupied in
  // either (with the grid half a cell off the simulated walls, 81 of 160
  // doors had the wrong closed heading with the line alone, 2 with a band).
  double closed_band_m = 0.05;
  // The closed heading chosen (an extreme, or a heading beyond the range
  // that scores better) is then set along the wall itself: the line from the
  // occupied cells behind the hinge to those past the free end, each side
  // wall_fit_window_m long from 0.1 m off the hinge and the free end, at
  // least wall_fit_min_cells on each (DoorMapper::WallHeading). The
  // extreme stays closed when that line is within wall_heading_tolerance_rad
  // of it (the leaf seen closed: its own lines are the better measure); a
  // line farther than wall_heading_max_turn_rad from the chosen heading is
  // not its wall. ClosedScore's band counts cells, and its search beyond the
  // range starts at half min_angle_diff_rad: a leaf seen 0.0757 rad short of
  // closed (random-418's r3, recessed, the wall face it sees 5.5 cm off its
  // hinge) got a closed heading 0.074-0.100 rad off in all 16 runs (0, 10,
  // 30, 45 deg, none and draws 1-3). On seeds 401-420 turned 0, 10 and 30
  // deg (none, draw 1: 591 doors) the line's own error was at most 0.018
  // rad; the chosen headings were off by more than 0.03 rad for 122 doors,
  // with the wall line for 1 (0.033). 0 (max turn): off.
  double wall_heading_tolerance_rad = 0.02;
  double wall_heading_max_turn_rad = 0.2;
  double wall_fit_window_m = 0.4;
  int wall_fit_min_cells = 3;
  // Beyond the paper, in the second pass (MapAll): every pose is refined by
  // matching its scan to where the first pass's returns piled up, as a mapper
  // does whose poses carry registration error. The reference is the first
  // pass's raw end points counted on a finer grid (match_resolution_m; a
  // 5 cm cell would pull every surface to its cell's centre), log(1 + count),
  // blurred by a Gaussian of match_blur_m and read between cell centres
  // (bilinear), so its peak is the middle of each pile. A correlative search
  // over +-window in steps (match_beams beams) is refined match_refinements
  // times at half the steps (1 cm, 0.0011 rad after two). The refined pose
  // must beat the given one by match_min_gain per beam used: with exact
  // poses (no noise) nothing moves, so the noise-free maps are as before.
  // The position has a Gaussian prior at the given one (sigma: half the
  // window) weighing match_prior_weight per beam at one sigma: without it a
  // corridor's walls leave the position along the corridor free, and the
  // search moved it by noise peaks of the reference (2 cm of noise became
  // 2.8 cm along the corridor in random-36, thickening the walls across it).
  // 270 beams (every second) at a gain of 0.02 and a prior of 0.02 each:
  // with 60 beams at 0.1 and 0.05, the gain asked for kept most noisy poses
  // where they were, and buildings turned 30 deg came out with walls a cell
  // thicker (registered error 1.3 / 0.9 cm and 0.0040 rad; now 0.7 / 0.5 cm
  // and 0.0022 rad). The total gain asked for (5.4) still keeps exact poses.
  // 0 windows turn registration off.
  double match_window_m = 0.04;
  double match_step_m = 0.02;
  double match_window_rad = 0.0175;
  double match_step_rad = 0.0044;
  int match_beams = 270;
  double match_min_gain = 0.02;
  double match_prior_weight = 0.02;
  double match_resolution_m = 0.02;
  double match_blur_m = 0.02;
  int match_refinements = 2;
  // Registration error to mimic: Gaussian noise added to every pose.
  double pose_noise_xy_m = 0.0;
  double pose_noise_theta_rad = 0.0;
  uint64_t seed = 1;
};

// A line object from one scan: a potential door leaf (a dynamic candidate) or
// a leaf-length edge of the scan's polygon.
struct LeafCandidate {
  Vec2 a, b;
  int scan = 0;
  Vec2 origin = Vec2::Zero();  // where the sensor stood (the side of the line it was seen from)
  bool freed = false;  // lined from the freed set
  // Lined from the freed set, and every cell of it but those within two
  // cells of its ends was free before the leaf stood there (its hits were
  // dynamic), held it for a while and was free again after.
  bool free_held_free = false;
  // A polygon edge whose returns were dynamic (MapperOptions::dynamic_edge_min_fraction).
  bool dynamic_edge = false;
  // A polygon edge or a scan's dynamic line: the cells 0.1-0.3 m past each
  // end (mostly) crossed by its own scan's beams (DoorMapper::SeenFreePast;
  // a line of the freed set has no scan of its own: true).
  bool free_past_a = true, free_past_b = true;
};

struct MapperStats {
  int scans = 0;
  long dynamic_points = 0;       // in transient cells
  long freed_points = 0;         // seen-occupied cells that became free
  int leaf_candidates = 0;
  // With pose noise added (MapperOptions::pose_noise_*), in the registering
  // pass: sums over its scans of the squared error, map-frame x, y and
  // heading, of the noisy poses and of the registered ones, against the
  // poses the noise was added to.
  int registered_scans = 0;
  Eigen::Vector3d noise_sq_sum = Eigen::Vector3d::Zero(), registered_sq_sum = Eigen::Vector3d::Zero();
};

// Where a log record's scan was taken: the truth's pose when the record has
// one, else its odometry (CARMEN's corrected logs carry corrected poses
// there), times the laser mount.
inline Pose2 LaserPose(const LogRecord& r) { return (r.truth ? r.truth->pose : r.odom) * r.robot_T_laser; }

// Occupancy-grid mapping with known poses that detects doors (Sec. III):
// transient and seen-occupied cell attributes classify measurements as
// dynamic; dynamic points are clustered (Eq. 1), fitted with lines (Eq. 2)
// and kept as potential door leaves; leaves whose end points meet at a common
// hinge and that are seen at distinguishable angles become doors, which are
// then cut out of the grid (hinge cells stay).
class DoorMapper {
 public:
  // The grid covers [min_corner, max_corner] (metres, map frame).
  DoorMapper(const Vec2& min_corner, const Vec2& max_corner, const MapperOptions& options = {});

  // Integrates one scan taken from map_T_laser.
  void AddScan(const Pose2& map_T_laser, const LaserScan& scan);

  // Integrates a whole log, each scan from LaserPose(record); two passes
  // when options.two_pass. progress(done, total) is called every 100 scans.
  void MapAll(const std::vector<LogRecord>& log, const std::function<void(size_t, size_t)>& progress = {});

  // Starts the second pass over the same scans (MapAll calls it): the grid,
  // candidates and statistics restart, the transient cells and the scans'
  // polygon edges are kept, the pose noise repeats.
  void StartSecondPass();

  // Doors found so far (extraction runs on the candidates collected). With
  // swept: per door, the opening angles (as the door's own) over which its
  // leaf was seen at all: its range widened by angles seen too rarely to
  // count as one of its angles but never together with them (the leaf's
  // cells there are cleared too).
  std::vector<Door> ExtractDoors(std::vector<std::pair<double, double>>* swept = nullptr) const;

  // The static grid with the doors' leaves removed (hinges kept) and the doors.
  DoorMap Finish() const;

  const OccupancyGrid& grid() const { return grid_; }
  const std::vector<LeafCandidate>& candidates() const { return candidates_; }
  const MapperStats& stats() const { return stats_; }
  const MapperOptions& options() const { return options_; }

 private:
  // A cell's log-odds and flags; the finished grid's layer too unless told
  // (a return marks that layer's cell itself, MapperOptions::mark_normal_beams).
  void UpdateCell(int index, float delta, std::vector<int>* went_low, bool finished_layer = true);
  // Lines the groups of the freed set that have stopped growing.
  void LineFreedSet(int scan_index, const Vec2& origin);
  // returns: the scan's end points, to extend short dynamic lines (none for
  // the freed set, which spans scans).
  void FindLines(const std::vector<Vec2>& points, int scan, const Vec2& origin,
                 const std::vector<Vec2>* returns = nullptr);
  // Grows [s_lo, s_hi] (along u from centroid) over the returns within
  // extend_line_distance_m of the line, contiguous (gaps below
  // extend_max_gap_m); whether it grew.
  bool ExtendAlong(const std::vector<Vec2>& returns, const Vec2& centroid, const Vec2& u, double* s_lo,
                   double* s_hi) const;
  LeafCandidate Observed(const Vec2& a, const Vec2& b, int scan, const Vec2& origin) const;
  // Whether a leaf-length polygon edge of this scan is a dynamic candidate
  // (MapperOptions::dynamic_edge_min_fraction): dynamic_beams, sorted, are
  // the scan's beams whose returns were dynamic; this scan's dynamic lines
  // are candidates_ from first_candidate on.
  bool IsDynamicEdge(const ScanSegment& edge, const LeafCandidate& c, const std::vector<int>& dynamic_beams,
                     size_t first_candidate) const;
  // The finished grid's layer alone: a hit (delta > 0) adds
  // grid_hit_log_odds, a miss delta (MapperOptions::grid_hit_log_odds).
  void UpdateFinishedLayer(int index, float delta);
  // The unit normal into the surface beam b's return came from, where its
  // neighbours in the scan show one (MapperOptions::mark_normal_beams), else
  // none. `along` is the beam's direction; `ends` holds the scan's end
  // points in the map, by beam.
  std::optional<Vec2> SurfaceNormal(const LaserScan& scan, const std::vector<Vec2>& ends, int b,
                                    const Vec2& along) const;
  double ClosedScore(const Vec2& hinge, double heading, double length) const;
  // A door's closed heading, and its range relative to it, from the range
  // observed about the hinge, [ref + lo, ref + hi]: the extreme that lines
  // up with the wall better, or a heading beyond one (within the rotation
  // bound) that lines up with it by closed_score_margin more.
  struct ClosedFit {
    double heading = 0.0;
    double opening_min = 0.0, opening_max = 0.0;
    double best_score = 0.0;  // the best ClosedScore at the extremes or beyond them
  };
  ClosedFit FitClosed(const Vec2& hinge, double ref, double lo, double hi, double length) const;
  // Distance from the hinge along heading to the first cell past from_m
  // never seen free (a closed leaf's frame); -1 when there is none within
  // closed_frame_search_m, or the cell at from_m was never free either.
  double FrameDistance(const Vec2& hinge, double heading, double from_m) const;
  // The heading, from the hinge toward the free end, of the wall a leaf of
  // `length` at about `heading` closes into (MapperOptions::
  // wall_fit_window_m): through the occupied cells behind the hinge and past
  // the free end within 0.15 m across the line, from the median of each
  // side's, then three times through their means within two cells of the
  // wall found. NaN when a side has fewer than wall_fit_min_cells.
  double WallHeading(const Vec2& hinge, double heading, double length) const;
  // Sets `fit`'s closed heading along the wall (WallHeading; MapperOptions::
  // wall_heading_tolerance_rad), its range relative to it from the observed
  // one, [ref + lo, ref + hi], never past closed.
  void AlignClosedWithWall(const Vec2& hinge, double ref, double lo, double hi, double length,
                           ClosedFit* fit) const;
  bool IsWallPiece(const Vec2& near_end, const Vec2& far_end) const;
  // Whether the cells just past far_end, along the line from near_end, were seen free.
  bool EndsInFree(const Vec2& near_end, const Vec2& far_end) const;
  // Whether most cells 0.1-0.3 m past far_end, on the line from near_end,
  // were crossed by a beam of scan `scan` (called while it is the last).
  bool SeenFreePast(const Vec2& near_end, const Vec2& far_end, int scan) const;
  // Whether an observation's far end is the leaf's: MapperOptions::
  // length_from_free_ends and free_past_in_own_scan.
  bool EndsInView(const LeafCandidate& o, bool dynamic, const Vec2& near_end, const Vec2& far_end) const;
  // Where CellsAlong and ScansSeenThrough start on a door's line: past the
  // hinge's own cells.
  static constexpr double kAlongFromHingeM = 0.15;
  // And where CellsAlong and ScansWithReturnsAlong end: short of the
  // shortest leaf's far end.
  double AlongToM() const { return options_.leaf_min_m - 0.05; }
  // The grid's cells on the line from hinge at heading, kAlongFromHingeM to
  // leaf_min_m - 0.05 m out (those in bounds).
  std::vector<int> CellsAlong(const Vec2& hinge, double heading) const;
  // Of those cells, how many were once seen free (kEverLow).
  int EverFreeCellsAlong(const Vec2& hinge, double heading) const;
  // Over the same cells, the median of how many of scans had a return in
  // the cell (MapperOptions::held_cells_min_fraction).
  int ScansHeldAlong(const Vec2& hinge, double heading, const std::vector<int>& scans) const;
  // How many of scans had a return within MapperOptions::
  // wall_edge_return_distance_m of that line, kAlongFromHingeM to
  // leaf_min_m - 0.05 m out (MapperOptions::wall_edge_min_return_fraction).
  int ScansWithReturnsAlong(const Vec2& hinge, double heading, const std::vector<int>& scans) const;
  // How many of scans had a beam that crossed that line kAlongFromHingeM to
  // `to` from the hinge and returned MapperOptions::moved_seen_past_m or
  // more beyond it: the place seen through.
  int ScansSeenThrough(const Vec2& hinge, double heading, double to, const std::vector<int>& scans) const;
  // Scan `scan`'s return cells in hit_cells_.
  struct ScanHits {
    std::vector<int>::const_iterator begin, end;
  };
  ScanHits HitsOf(int scan) const;
  // The world position of grid cell index i's centre.
  Vec2 CellCentre(int i) const;
  // Whether an occupied cell lies within MapperOptions::wall_search_cells of p.
  bool NearOccupied(const Vec2& p) const;
  bool LiesOnWall(const LeafCandidate& c) const;
  // Whether the last MapperOptions::wall_end_m of the line from near_end to
  // far_end lies on the wall (as LiesOnWall tests a candidate's middle).
  bool EndsOnWall(const Vec2& near_end, const Vec2& far_end) const;
  Pose2 Register(const Pose2& guess, const LaserScan& scan) const;

  MapperOptions options_;
  LineExtractor extractor_;
  OccupancyGrid grid_;
  // Per cell, door_mapper.cc's kTransient, kSeenOccupied, kReported,
  // kCrossed, kDynamicSeenOccupied and kEverLow (once below low_probability).
  std::vector<uint8_t> flags_;
  std::vector<float> sum_x_, sum_y_;    // mean hit point per cell
  std::vector<uint16_t> hits_;
  // Returns per cell as the finished grid marks them (its layer's cells,
  // MapperOptions::mark_normal_beams), for Finish's rules.
  std::vector<uint16_t> grid_hits_;
  // Of those, the returns marked along a surface's normal
  // (MapperOptions::min_surfaceless_hits).
  std::vector<uint16_t> surface_hits_;
  std::vector<Vec2> ends_;  // AddScan's scratch: the scan's end points, by beam
  // Each scan's returns by the cell they marked, static or dynamic: scan k's
  // from hit_cells_begin_[k] to the next scan's (ScansHeldAlong and
  // ScansSeenThrough read them).
  std::vector<int> hit_cells_;
  std::vector<size_t> hit_cells_begin_;
  std::vector<Vec2> scan_origins_;  // each scan's laser position (ScansSeenThrough)
  std::vector<uint32_t> crossings_;     // beams that crossed the cell (misses)
  std::vector<int> crossed_scan_;       // the last scan one did (-1: none)
  // The same for the dynamic measurements in transient cells: their own
  // log-odds, mean point, count, and the scans of the first and last.
  std::vector<float> dyn_log_odds_, dyn_sum_x_, dyn_sum_y_;
  // The finished grid's layer (MapperOptions::grid_hit_log_odds; empty
  // when there is none).
  std::vector<float> grid_log_odds_;
  std::vector<uint16_t> dyn_hits_;
  std::vector<int> dyn_first_scan_, dyn_last_scan_;
  std::vector<LeafCandidate> candidates_;
  std::vector<LeafCandidate> scan_segments_;  // leaf-length polygon edges of every scan
  std::vector<LeafCandidate> wall_segments_;  // longer edges (walls; closed flush doors)
  // A point of the freed set: a cell's mean point, the scan that freed it,
  // and whether its hits were dynamic (a transient cell's).
  struct Freed {
    Vec2 point;
    int scan;
    bool dynamic;
  };
  std::vector<Freed> freed_;
  bool second_pass_ = false;
  std::vector<float> reference_hits_;  // the first pass's end points per fine cell; then log(1 + them), blurred
  int ref_width_ = 0, ref_height_ = 0;
  std::mt19937_64 rng_;
  MapperStats stats_;
};

}  // namespace doornav::mapping

#endif  // DOORNAV_MAPPING_DOOR_MAPPER_H_
