// Strip charts over the last 10 s: roll phi and steer delta [deg]; steer torque T_delta [N m] and the
// steer-rate command [rad/s] (these two come from bikesim/cycle, i.e. with the bridge reading the ring, or a replay).
import uPlot from "uplot";
import type { ChartPoint } from "./types";

const kWindow_s = 10;
const kDeg = 180 / Math.PI;

// One strip chart: two series against t [s]; both charts of the panel look alike but for the title and the series.
function twoSeriesChart(container: HTMLElement, title: string, a: uPlot.Series, b: uPlot.Series): uPlot {
  const axes = [{ stroke: "#ddd", grid: { stroke: "#444" } }, { stroke: "#ddd", grid: { stroke: "#444" } }];
  return new uPlot(
    {
      title,
      width: 520, // the panel sizes itself to the charts
      height: 130, axes, legend: { show: true },
      scales: { x: { time: false } },
      series: [{ label: "t [s]" }, a, b],
    },
    [[], [], []],
    container,
  );
}

export class StripCharts {
  private points: ChartPoint[] = [];
  private angles: uPlot;
  private torques: uPlot;

  constructor(container: HTMLElement) {
    this.angles = twoSeriesChart(container, "roll φ, steer δ [deg]",
      { label: "φ", stroke: "#ff6b6b", width: 2 }, { label: "δ", stroke: "#4dabf7", width: 2 });
    this.torques = twoSeriesChart(container, "steer torque T_δ [N·m], steer-rate command [rad/s]",
      { label: "T_δ", stroke: "#ffd43b", width: 2 }, { label: "δ̇ cmd", stroke: "#69db7c", width: 2 });
  }

  clear(): void {
    this.points = [];
  }

  add(p: ChartPoint): void {
    if (this.points.length && p.t_s <= this.points[this.points.length - 1].t_s) {
      if (p.t_s < this.points[this.points.length - 1].t_s - 1) this.points = []; // time went back: new run
      else return;
    }
    this.points.push(p);
    const start = p.t_s - kWindow_s;
    while (this.points.length && this.points[0].t_s < start) this.points.shift();
  }

  redraw(): void {
    const t = this.points.map((p) => p.t_s);
    this.angles.setData([t, this.points.map((p) => p.phi_rad * kDeg), this.points.map((p) => p.delta_rad * kDeg)]);
    this.torques.setData([t, this.points.map((p) => p.T_delta_Nm), this.points.map((p) => p.deltadot_cmd_radps)]);
  }
}
