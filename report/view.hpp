// The report as text: every value already formatted (R5), ready for the logic-less templates.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace upanel::report {

/// A label/value pair of the report header ("Wall time", "2.95 s").
struct Fact {
  std::string label;
  std::string value;
  std::string css;  ///< extra CSS class of the value ("" = none), e.g. "mono"
};

/// A table cell.
struct Cell {
  std::string text;
  bool numeric = false;  ///< right-aligned with tabular figures
  std::string css;       ///< extra class: "pass", "fail", "muted", "key"
  std::string bar;       ///< CSS width ("42.1%") of a bar drawn behind the text; "" = none
  std::string title;     ///< tooltip ("" = none)
  std::string swatch;    ///< CSS colour of a legend swatch before the text (a run's plot colour); "" = none
};

/// A table with a header row; `download_id` names its CSV in the page's data ("" = none).
struct Table {
  std::string caption;
  std::vector<Cell> header;
  std::vector<std::vector<Cell>> rows;
  std::string note;
  std::string download_id;
  std::string download_file;  ///< suggested file name of the CSV download
  [[nodiscard]] bool empty() const { return rows.empty(); }
};

/// An interactive plot: its data and options are in ReportView::data_json under `id`.
struct Plot {
  std::string id;
  std::string title;
  std::string note;   ///< one line under the plot ("" = none)
  std::string file;   ///< CSV download file name
  bool wide = false;  ///< spans the full width of the grid
  /// The default y range leaves out the start transient: the button that shows it ("" = none)
  /// and its tooltip (what is left out and how far the spike reaches).
  std::string start_toggle;
  std::string start_title;
};

/// Plots shown together (one body's coefficients); zoom is synchronised within a group.
struct PlotGroup {
  std::string anchor;
  std::string title;
  std::string note;
  std::vector<Plot> plots;
  /// Coefficients that are zero to round-off throughout (lateral loads of a symmetric case):
  /// drawn smaller, after the others, on a fixed axis.
  std::vector<Plot> minor_plots;
};

/// An embedded image (data URI).
struct Image {
  std::string src;
  std::string alt;
  std::string caption;
};

/// The animation: an embedded data URI or a link relative to the report.
struct Video {
  std::string src;
  std::string type;  ///< MIME type, e.g. "video/mp4"
  std::string caption;
  bool embedded = false;
  bool playable = true;  ///< false for containers browsers do not play (MJPEG .avi): link only
  std::string link;      ///< relative link to the file next to the report ("" when embedded)
};

/// The animation and frame strip of one rendered view.
struct AnimationView {
  std::string heading;       ///< "top view"; "" for the single-view layout (no heading)
  std::string anchor;        ///< element id, e.g. "run-wing-animation-top"
  bool needs_video = false;  ///< frames but no animation: the page says how to make one
  std::optional<Video> video;
  std::vector<Image> strip;  ///< frames between the first and the last, evenly spaced
  std::string strip_note;    ///< "6 of the 24 frames, evenly spaced between the first and the last"
};

/// Per-run content that is not overlaid: images, animation, frame strip, resolved case.
struct RunSection {
  std::string anchor;
  std::string heading;
  std::vector<Image> images;         ///< first and last frame (one for a single snapshot)
  bool needs_frames = false;         ///< no frames rendered: the page says how to render them
  std::string render_command;        ///< "upanel render RUN_DIR --video"
  std::string report_command;        ///< "upanel report RUN_DIR"
  std::vector<AnimationView> views;  ///< one per rendered view, in the manifest's order
  std::string case_file;
  std::string yaml;
};

/// A tick of the 3-D view's colour bar.
struct Tick {
  std::string label;
  std::string position;  ///< CSS left offset ("25.0%")
};

/// The interactive 3-D view of a run's snapshots (three.js); it opens at the last.
struct View3D {
  std::string caption;      ///< of the last snapshot; the page shows each snapshot's own as it steps
  std::string field_label;  ///< colour bar title, e.g. "Cp"
  std::string gradient;     ///< CSS linear-gradient of the colour bar
  std::vector<Tick> ticks;  ///< low end first; a clipped end's label starts with "≤" or "≥"
  /// "" when every panel lies within the range; else how many panels lie beyond it and how far
  /// ("Beyond the colour range, drawn in its end colours: 22 panels below -1.62 (lowest -40.2).")
  std::string clip_note;   ///< of the last snapshot, as caption
  std::string data_json;   ///< geometry as base64 Float32/Int32/Uint8 arrays (report/view3d.cpp)
  int snapshots = 1;       ///< snapshots the view steps through
  std::string step_label;  ///< "t = 10 s (step 50)": the last snapshot's, as the view opens
  /// "" when every snapshot of the run is embedded; else which ones are ("11 of the 51 snapshots, ...").
  std::string steps_note;
};

/// An entry of the table of contents.
struct TocEntry {
  std::string anchor;
  std::string title;
};

/// The whole report.
struct ReportView {
  std::string title;
  std::string description;
  std::string generator;  ///< "upanel report (upanel 0.1.0, git abc1234)"
  std::string generated;  ///< "2026-12-14 18:39 UTC"
  bool comparison = false;
  std::string status_text;         ///< single run: "completed", "numerical failure", "interrupted", "collision"
  std::string status_css;          ///< "ok", "fail", "warn"
  std::string status_message;      ///< what happened when not completed
  std::vector<Fact> facts;         ///< header grid
  Table runs_overview;             ///< comparison: one column per run
  std::vector<std::string> notes;  ///< remarks shown under the header (missing products, ...)

  Table key_results;  ///< body totals at the last step
  Table geometry;     ///< rows: properties; columns: bodies (of every run)

  bool steady = false;  ///< every run has one loads row: tables instead of time histories
  Table loads_table;    ///< every coefficient at the last step, bodies and components
  std::vector<PlotGroup> load_groups;
  std::string loads_note;

  /// Free bodies (flight.csv): a table per run and free body (start, end, extremes), then
  /// attitude, position, rates and load factor against time, one line per free body and run.
  std::vector<Table> flight_tables;
  std::vector<Plot> flight_plots;
  std::string flight_note;           ///< what is plotted and the sign conventions
  std::string flight_constant_note;  ///< the quantities left out because they never change ("" = none)

  std::vector<Plot> section_plots;
  std::string sections_note;
  std::vector<Plot> chordwise_plots;  ///< Cp(x/c) at the chosen span stations (chordwise.csv)
  std::string chordwise_note;
  std::vector<Plot> cut_plots;  ///< Cp along the plane cuts (cuts.csv)
  std::string cuts_note;
  std::vector<Plot> probe_plots;
  Table probe_table;      ///< steady runs: Cp per probe
  Table harmonics_table;  ///< a rotor's probes: amplitudes of the harmonics of the rotation
  std::string harmonics_note;
  /// A sweep's comparison (BuildOptions::sweep_table): the members with their values and end
  /// loads, and loads against the first numeric swept key (polars; extremes of unsteady runs).
  Table sweep_table;
  std::vector<Plot> sweep_plots;
  std::string sweep_note;
  std::string frames_hint;  ///< a comparison where no run has frames: said once instead of per run

  bool has_validation = false;
  std::string validation_summary;  ///< "3 of 3 checks pass"
  std::string validation_css;      ///< "pass" / "fail"
  Table validation_table;
  std::vector<Plot> validation_plots;
  std::string validation_note;

  std::vector<RunSection> runs;
  std::optional<View3D> view3d;

  Table diagnostics;
  Table phases;
  std::vector<Plot> cost_plots;  ///< per step: linear solve, wake size, time by phase (steps.csv)

  std::vector<TocEntry> toc;
  std::string data_json;  ///< {"plots": {id: spec}, "downloads": {id: {file, csv}}}
};

}  // namespace upanel::report
