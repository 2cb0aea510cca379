"""The README's quoted results, written from the gate's baseline (used by scripts/regress.py).

Three places quote results: the worked example's summary lines and the sentence after it (the
rendered nominal run: baseline["render"]["nominal"]), the events excerpt of the same run (from
its events.jsonl, when the run's folder is at hand), and the suite table of the regression
section (every baseline entry of the detection model), between the markers
<!-- regress:suite begin --> and <!-- regress:suite end -->.
`problems` lists every quoted value that disagrees; `rewrite` makes them agree.
"""
import json
import os
import re

BEGIN = "<!-- regress:suite begin (written by scripts/regress.py update) -->"
END = "<!-- regress:suite end -->"
EVENTS_INTRO = "(control-level switches left out, long lines cut):\n\n```\n"
EVENT_LINE_MAX = 117  # an event is cut after its last field that keeps the line this short


def fixed(v, digits, scale=1.0):
    return "-" if v is None else f"{v * scale:.{digits}f}"


def summary_patterns(e):
    """(regex, replacement) pairs of the worked example for the baseline entry e."""
    return [
        (r"(  sim time +)[\d.]+( s in)", rf"\g<1>{fixed(e['sim_time_s'], 3)}\g<2>"),
        (r"(  time to grasp +)[\d.-]+( s)", rf"\g<1>{fixed(e['time_to_grasp_s'], 2)}\g<2>"),
        (r"(  grasp error +)[\d.-]+( mm, )[\d.-]+( deg)",
         rf"\g<1>{fixed(e['grasp_position_error_m'], 1, 1000.0)}\g<2>"
         rf"{fixed(e['grasp_orientation_error_deg'], 2)}\g<3>"),
        (r"(  valve turned +)[\d.-]+( deg)", rf"\g<1>{fixed(e['valve_turned_deg'], 1)}\g<2>"),
        (r"(  RMS to demos +)[\d.-]+( mm)",
         rf"\g<1>{fixed(e['rms_to_demo_mean_m'], 1, 1000.0)}\g<2>"),
        (r"(  detection rate +)[\d.-]+( %)",
         rf"\g<1>{fixed(e.get('detection_rate'), 1, 100.0)}\g<2>"),
        (r"(  vehicle excursion )[\d.-]+( m)", rf"\g<1>{fixed(e['vehicle_excursion_m'], 3)}\g<2>"),
        (r"(grasps valve 1 )\d+( s in \()[\d.]+( mm and )[\d.]+( deg from the ideal grasp)",
         rf"\g<1>{fixed(e['time_to_grasp_s'], 0)}\g<2>"
         rf"{fixed(e['grasp_position_error_m'], 1, 1000.0)}\g<3>"
         rf"{fixed(e['grasp_orientation_error_deg'], 1)}\g<4>"),
        (r"(turns it by )[\d.]+( deg \(the task asks)",
         rf"\g<1>{fixed(e['valve_turned_deg'], 1)}\g<2>"),
    ]


def suite_table(baseline, descriptions):
    lines = ["| scenario | exercises | outcome | grasp error | valve turned | time to grasp | "
             "RMS to demos |", "|---|---|---|---|---|---|---|"]
    for name, e in baseline["model"].items():
        what = re.split(r": | \(|; |\. ", descriptions.get(name, ""))[0]
        what = what.removeprefix("Exercises ")
        grasp = ("-" if e["grasp_position_error_m"] is None else
                 f"{fixed(e['grasp_position_error_m'], 1, 1000.0)} mm, "
                 f"{fixed(e['grasp_orientation_error_deg'], 2)} deg")
        turned = "-" if e["valve_turned_deg"] is None else f"{e['valve_turned_deg']:.1f} deg"
        t = "-" if e["time_to_grasp_s"] is None else f"{e['time_to_grasp_s']:.1f} s"
        rms = ("-" if e["rms_to_demo_mean_m"] is None else
               f"{fixed(e['rms_to_demo_mean_m'], 1, 1000.0)} mm")
        lines.append(f"| `{name}` | {what} | {e['outcome']} | {grasp} | {turned} | {t} | {rms} |")
    return "\n".join(lines)


def events_excerpt(events_path):
    """The worked example's events: every event but control-level switches, long lines cut."""
    out = []
    with open(events_path) as f:
        for line in f:
            event = json.loads(line)
            if event.get("type") in ("control_level", "contact", "contact_end"):
                continue
            text = ""
            for k, v in event.items():
                part = json.dumps({k: v}, separators=(",", ":"))[1:-1]
                if text and len(text) + len(part) + 2 > EVENT_LINE_MAX:
                    text += ",..."
                    break
                text += ("," if text else "") + part
            out.append("{" + text + "}")
    return "\n".join(out) + "\n"


def rendered(text, baseline, descriptions, events_path=None):
    """The README text with every quoted result taken from the baseline (and the events)."""
    nominal = baseline["render"].get("nominal")
    if nominal:
        for pattern, repl in summary_patterns(nominal):
            text = re.sub(pattern, repl, text, count=1)
    if events_path and os.path.exists(events_path) and EVENTS_INTRO in text:
        head, rest = text.split(EVENTS_INTRO, 1)
        _, tail = rest.split("```", 1)
        text = head + EVENTS_INTRO + events_excerpt(events_path) + "```" + tail
    if BEGIN in text and END in text:
        head, rest = text.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
        text = head + BEGIN + "\n" + suite_table(baseline, descriptions) + "\n" + END + tail
    return text


def problems(readme, baseline, descriptions, events_path=None):
    """Lines of the README that disagree with the baseline: [(quoted, expected)]."""
    with open(readme) as f:
        text = f.read()
    want = rendered(text, baseline, descriptions, events_path)
    if want == text:
        return []
    have_lines, want_lines = text.split("\n"), want.split("\n")
    if len(have_lines) != len(want_lines):
        return [("(the suite table or the events excerpt)", "a different number of lines")]
    return [(h, w) for h, w in zip(have_lines, want_lines) if h != w]


def rewrite(readme, baseline, descriptions, events_path=None):
    """Makes the README agree with the baseline; returns whether it changed."""
    with open(readme) as f:
        text = f.read()
    want = rendered(text, baseline, descriptions, events_path)
    if want == text:
        return False
    tmp = f"{readme}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(want)
    os.replace(tmp, readme)
    return True
