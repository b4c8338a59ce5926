"""The Markdown page: its lines and the plots it shows (drawn with matplotlib when asked), the
number formats of its tables, and writing a text file whole."""
import os


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


class Page:
    """Markdown lines and the plots they show; plots are drawn only when `draw`."""

    def __init__(self, out, draw):
        self.out, self.draw, self.lines, self.images = out, draw, [], []

    def add(self, *lines):
        self.lines.extend(lines)

    def plot(self, name, alt, draw, *args, dpi=100):
        """draw(plt, *args) returns a figure, saved as OUT/name and shown on the page."""
        self.images.append(name)
        if self.draw:
            plt = pyplot()
            fig = draw(plt, *args)
            fig.tight_layout()
            fig.savefig(os.path.join(self.out, name), dpi=dpi)
            plt.close(fig)
        self.lines.append(f"![{alt}]({name})\n")

    def picture(self, path, alt):
        """A picture a command wrote into OUT (path relative to it), shown on the page."""
        self.images.append(path)
        self.lines.append(f"![{alt}]({path})\n")

    def text(self):
        return "\n".join(self.lines) + "\n"


def cells_text(n):
    return f"{n / 1e6:.2f} M" if n >= 1e6 else f"{n / 1e3:.0f} k"


def ratio(x):
    return f"{x:.2f}x"


def ratio_range(values):
    """The lowest to the highest ratio, or the one."""
    return f"{min(values):.2f}–{max(values):.2f}x" if len(values) > 1 else ratio(values[0])


def num(n):
    """An integer with spaces between thousands: 2 753 206."""
    return f"{round(n):,}".replace(",", " ")


def write_text(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)
