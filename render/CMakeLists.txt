# render: Snapshot -> pixels (OSMesa, OpenCV). Filled by the rendering work (issue 4).
add_library(upanel_render INTERFACE)
add_library(upanel::render ALIAS upanel_render)
