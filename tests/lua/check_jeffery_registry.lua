-- Checks studies/jeffery.lua's body registry (offset_x, offset_y) and the member
-- set it reports: the members are the lattice points (i + 1/2) dx strictly inside
-- the ellipse centred at L/2 + offset dx (major axis a along y), and the
-- member_aspect is the aspect from their second moments with each member's own
-- dx^2 / 12, and member_tilt_deg its principal axis's angle. Recomputed here from the summary's parameters, independently of the
-- C++ (body:member_moments()), so a wrong registry, cut or moment fails.
local here = debug.getinfo(1, "S").source:match("^@(.*[/\\])") or ""
local reader = dofile(here .. "summary_reader.lua")
local summary = reader.open(param("summary", "", "path to summary.json"))
local p = summary.block("parameters")
local dx, L = summary.number("dx", p), summary.number("box", p)
local a, b = summary.number("a", p), summary.number("b", p)
local ox, oy = summary.number("offset_x", p), summary.number("offset_y", p)
assert(summary.number("jitter", p) == 0, "the check needs the unjittered lattice")
local n = math.floor(L / dx + 0.5)
local cx, cy = L / 2 + ox * dx, L / 2 + oy * dx
local count, sx, sy, sxx, syy, sxy = 0, 0, 0, 0, 0, 0
for i = 0, n - 1 do
  for j = 0, n - 1 do
    local x, y = (i + 0.5) * dx - cx, (j + 0.5) * dx - cy
    if (x / (b / 2))^2 + (y / (a / 2))^2 < 1 then
      count, sx, sy, sxx, syy, sxy = count + 1, sx + x, sy + y, sxx + x * x, syy + y * y, sxy + x * y
    end
  end
end
local vx = sxx / count - (sx / count)^2 + dx * dx / 12
local vy = syy / count - (sy / count)^2 + dx * dx / 12
local vxy = sxy / count - sx / count * sy / count
local expected = math.sqrt(vy / vx)
local tilt = math.deg(0.5 * math.atan(2 * vxy, vy - vx))  -- the cut's principal axis, from y towards x
local r = summary.block("results")
local got = summary.number("member_aspect", r)
slurry.log(string.format("registry (%g, %g) dx: %d members (summary %d), aspect %.6f (summary %.6f, %+.2f%% of a / b), "
                         .. "principal axis %+.4f deg (summary %+.4f)", ox, oy, count, summary.number("body_particles", r),
                         expected, got, 100 * (got / (a / b) - 1), tilt, summary.number("member_tilt_deg", r)))
reader.check_bounds({
  { "|body_particles - lattice cut|", math.abs(summary.number("body_particles", r) - count), 0 },
  { "|member_aspect / recomputed - 1|", math.abs(got / expected - 1), 1e-9 },
  { "|member_aspect_error - (member_aspect / (a/b) - 1)|",
    math.abs(summary.number("member_aspect_error", r) - (got / (a / b) - 1)), 1e-12 },
  { "|member_tilt_deg - recomputed| [deg]", math.abs(summary.number("member_tilt_deg", r) - tilt), 1e-9 },
})
