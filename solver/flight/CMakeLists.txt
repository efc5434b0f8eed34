# upanel::flight: rigid-body flight dynamics (6-DOF Newton-Euler equations, RK4), pure: the loads
# come from a callback (docs/flight.md). Not yet coupled to the solver (issue 22).
add_library(upanel_flight STATIC rigid_body.cpp)
add_library(upanel::flight ALIAS upanel_flight)
target_link_libraries(upanel_flight PUBLIC upanel::common PRIVATE upanel::geometry upanel::warnings)
