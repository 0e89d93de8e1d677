# The report's foothold cost map, section 2.2 (quadnav.maps.report_cost.ReportCostModel).
# cost = normalise(slope_weight * slope + slope_difference_weight * slope_difference
#                  + step_weight * step), then a box average; values in [0, 1], NaN = unknown.
_target_: quadnav.maps.report_cost.ReportCostModel
a: 57.352                # slope fit: slope_deg = a * atan(b * grad_scale * grad) (report)
b: 99.36                 # slope fit (report)
grad_scale: 0.01         # the fit takes the gradient in m per cm (a ~ 180/pi, b ~ 100): 0.01 makes
                         # slope_deg ~ atan(grad) in degrees; 1.0 applies the printed formula as is
foot_width: 0.1          # side of the heuristics' square window (metres): the end effector's width
                         # (robosimian's foot radius is 0.05; the report says "width equal to the radius")
max_slope_deg: 20.0      # mean slopes up to this cost nothing (published code's max non-penalised slope)
edge_slope_deg: 60.0     # cells steeper than this are edges, ignored by the slope heuristic
critical_step: 0.05      # height range in the window (metres) above which the step heuristic costs
slope_weight: 1.0        # weight of the slope heuristic (per degree above max_slope_deg)
slope_difference_weight: 1.0   # weight of the cumulative slope-difference heuristic (per degree)
step_weight: 0.0         # weight of the step-height heuristic (per metre above critical_step); 0 = off
box_size: 0.2            # side of the final box average (metres)
edge_step_m: 0.05        # a block face: two neighbouring cells whose heights differ by more than this (metres, > 0)
edge_clearance_m: 0.06   # cells closer than this to a block face cost 1 (metres): the foot's radius plus a margin
                         # (robosimian 0.05 + 0.01), so no foothold lets the foot's sphere clip the face; 0 = off.
                         # 0.08 (a 3 cm margin) thins the footholds on world=blocks enough to triple the step search
