"""The pieces of a page that PLplot's svg device writes, as the figure tests
read them (tests/plot/test_plot.py, tests/cli/test_map_image.py): every
polyline (stroke colour, points), the filled ones also by fill colour and
bounding box, and every text (anchor position, content), all in the page
frame (y up, as PLplot draws)."""
import xml.etree.ElementTree as ET


class SvgPage:
    def __init__(self, path):
        self.ok = False
        self.polylines, self.fills, self.texts = [], [], []
        try:
            root = ET.parse(path).getroot()
        except (OSError, ET.ParseError) as exc:
            self.error = str(exc)
            return
        self.width, self.height = root.get("width"), root.get("height")
        for e in root.iter():
            tag = e.tag.split("}")[-1]
            if tag == "polyline":
                pts = [tuple(float(v) for v in p.split(",")) for p in e.get("points").split()]
                self.polylines.append((e.get("stroke").upper(), pts))
                if e.get("fill", "none") != "none":
                    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
                    self.fills.append((e.get("fill").upper(), min(xs), max(xs), min(ys), max(ys)))
            elif tag == "text":
                m = [float(v) for v in e.get("transform").replace("matrix(", "").rstrip(")").split()]
                self.texts.append((m[4], m[5], "".join(e.itertext())))
        self.ok = True

    def text_list(self):
        return [t for _, _, t in self.texts]

    def numbers(self):
        """The texts that are numbers (tick labels): (x, y, value)."""
        out = []
        for x, y, t in self.texts:
            try:
                out.append((x, y, float(t)))
            except ValueError:
                pass
        return out
