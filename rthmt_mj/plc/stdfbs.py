"""IEC 61131-3's standard function blocks: TON, TOF, TP, R_TRIG, F_TRIG, CTU, CTD. Timers read
the PLC clock (stdlib.CLOCK.now_ms), which the runtime advances by the cycle time every scan,
as TwinCAT's timers follow the task time."""
from __future__ import annotations

from .stdlib import CLOCK  # stdlib imports this module after CLOCK exists

# ---------------------------------------------------------------- standard function blocks
class _Timer:
    """IN, PT -> Q, ET: the state the three IEC timers share."""
    __slots__ = ("v_in", "v_pt", "v_q", "v_et", "_start", "_prev")
    INPUTS = ("in", "pt")
    OUTPUTS = ("q", "et")
    TYPES = {"in": "BOOL", "pt": "TIME", "q": "BOOL", "et": "TIME"}

    def __init__(self):
        self.v_in = False
        self.v_pt = 0
        self.v_q = False
        self.v_et = 0
        self._start = 0
        self._prev = False


class FB_TON(_Timer):
    """On-delay: Q rises when IN has been TRUE for PT; ET counts up to PT."""
    __slots__ = ()

    def run(self):
        now = CLOCK.now_ms
        if self.v_in:
            if not self._prev:
                self._start = now
            et = now - self._start
            if et >= self.v_pt:
                self.v_q, self.v_et = True, self.v_pt
            else:
                self.v_q, self.v_et = False, et
        else:
            self.v_q, self.v_et = False, 0
        self._prev = self.v_in


class FB_TOF(_Timer):
    """Off-delay: Q follows IN up and falls PT after IN fell."""
    __slots__ = ()

    def run(self):
        now = CLOCK.now_ms
        if self.v_in:
            self.v_q, self.v_et = True, 0
        else:
            if self._prev:
                self._start = now
            if self.v_q:
                et = now - self._start
                if et >= self.v_pt:
                    self.v_q, self.v_et = False, self.v_pt
                else:
                    self.v_et = et
        self._prev = self.v_in


class FB_TP(_Timer):
    """Pulse: Q TRUE for PT from a rising edge of IN."""
    __slots__ = ()

    def run(self):
        now = CLOCK.now_ms
        if self.v_in and not self._prev and not self.v_q:
            self.v_q, self._start = True, now
        if self.v_q:
            et = now - self._start
            if et >= self.v_pt:
                self.v_q, self.v_et = False, self.v_pt
            else:
                self.v_et = et
        elif not self.v_in:
            self.v_et = 0
        self._prev = self.v_in


class _Edge:
    """CLK -> Q: the state both edge detectors share."""
    __slots__ = ("v_clk", "v_q", "_m")
    INPUTS = ("clk",)
    OUTPUTS = ("q",)
    TYPES = {"clk": "BOOL", "q": "BOOL"}

    def __init__(self):
        self.v_clk = False
        self.v_q = False
        self._m = False


class FB_R_TRIG(_Edge):
    __slots__ = ()

    def run(self):
        self.v_q = self.v_clk and not self._m
        self._m = self.v_clk


class FB_F_TRIG(_Edge):
    __slots__ = ()

    def run(self):
        self.v_q = (not self.v_clk) and self._m
        self._m = self.v_clk


class FB_CTU:
    __slots__ = ("v_cu", "v_reset", "v_pv", "v_q", "v_cv", "_m")
    INPUTS = ("cu", "reset", "pv")
    OUTPUTS = ("q", "cv")
    TYPES = {"cu": "BOOL", "reset": "BOOL", "pv": "WORD", "q": "BOOL", "cv": "WORD"}

    def __init__(self):
        self.v_cu = self.v_reset = self.v_q = self._m = False
        self.v_pv = self.v_cv = 0

    def run(self):
        if self.v_reset:
            self.v_cv = 0
        elif self.v_cu and not self._m and self.v_cv < 0xFFFF:
            self.v_cv += 1
        self._m = self.v_cu
        self.v_q = self.v_cv >= self.v_pv


class FB_CTD:
    __slots__ = ("v_cd", "v_load", "v_pv", "v_q", "v_cv", "_m")
    INPUTS = ("cd", "load", "pv")
    OUTPUTS = ("q", "cv")
    TYPES = {"cd": "BOOL", "load": "BOOL", "pv": "WORD", "q": "BOOL", "cv": "WORD"}

    def __init__(self):
        self.v_cd = self.v_load = self.v_q = self._m = False
        self.v_pv = self.v_cv = 0

    def run(self):
        if self.v_load:
            self.v_cv = self.v_pv
        elif self.v_cd and not self._m and self.v_cv > 0:
            self.v_cv -= 1
        self._m = self.v_cd
        self.v_q = self.v_cv <= 0


STANDARD_FBS = {"TON": FB_TON, "TOF": FB_TOF, "TP": FB_TP, "R_TRIG": FB_R_TRIG,
                "F_TRIG": FB_F_TRIG, "CTU": FB_CTU, "CTD": FB_CTD}
