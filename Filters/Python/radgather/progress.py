"""A text progress bar on VTK progress events.

    from radgather.progress import ProgressBar
    bar = ProgressBar(stream=sys.stderr)
    bar.watch(radiosity, "radiosity"); bar.watch(gather, "gather")

Each watched algorithm draws `name [#####.....]  42%` on one line, updated in place, and
ends the line at 100 %.
"""
import sys

from vtkmodules.vtkCommonCore import vtkCommand


class ProgressBar:
    def __init__(self, width=40, stream=None):
        self.width = width
        self.stream = stream if stream is not None else sys.stderr
        self.last = {}
        self.history = {}  # name -> list of progress values seen (for tests)

    def draw(self, name, fraction):
        filled = int(round(self.width * fraction))
        bar = "#" * filled + "." * (self.width - filled)
        self.stream.write("\r%-10s [%s] %3d%%" % (name, bar, int(round(100 * fraction))))
        if fraction >= 1.0:
            self.stream.write("\n")
        self.stream.flush()

    def watch(self, algorithm, name=None):
        name = name or algorithm.GetClassName()
        self.history[name] = []

        def on_progress(obj, _event):
            f = obj.GetProgress()
            self.history[name].append(f)
            pct = int(100 * f)
            if pct != self.last.get(name):
                self.last[name] = pct
                self.draw(name, f)

        def on_start(obj, _event):
            self.last.pop(name, None)

        def on_end(obj, _event):
            if self.last.get(name) != 100:
                self.last[name] = 100
                self.draw(name, 1.0)

        algorithm.AddObserver(vtkCommand.StartEvent, on_start)
        algorithm.AddObserver(vtkCommand.ProgressEvent, on_progress)
        algorithm.AddObserver(vtkCommand.EndEvent, on_end)
        return self
