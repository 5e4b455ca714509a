"""A book-2 D3DApp in a live window reading the DirectInput keyboard and mouse: prints what
each poll sees when it changes; 'Q' posts WM_CLOSE (the close button's message)."""
from d3d9emu import *
from d3d9emu import app
from d3d9emu.app import D3DApp, DirectInput


class InputDemo(D3DApp):
    def __init__(self):
        D3DApp.__init__(self, None, "d3d9emu book2 input", D3DDEVTYPE_HAL, D3DCREATE_HARDWARE_VERTEXPROCESSING,
                        window=True)
        self.last = None
        self.mouse = [0, 0]
        self.frames = 0
        self.pending = None

    def updateScene(self, dt):
        app.gDInput.poll()
        self.mouse[0] += int(app.gDInput.mouseDX())
        self.mouse[1] += int(app.gDInput.mouseDY())
        now = (app.gDInput.keyDown(DIK_W), app.gDInput.mouseButtonDown(0), tuple(self.mouse))
        if now != self.last and self.frames >= 2:
            self.pending = "input W=%d LMB=%d mouse=%d,%d" % (now[0], now[1], now[2][0], now[2][1])
        self.last = now

    def drawScene(self):
        self.frames += 1
        colour = 0xFF208020 if app.gDInput.keyDown(DIK_W) else 0xFF404040
        app.gd3dDevice.Clear(0, 0, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, colour, 1.0, 0)
        app.gd3dDevice.Present(0, 0, 0, 0)
        if self.pending:                  # said once the frame showing it is presented
            print(self.pending, flush=True)
            self.pending = None
        if self.frames == 3:
            print("ready", flush=True)

    def msgProc(self, msg, wParam, lParam):
        if msg == app.WM_KEYDOWN and wParam == ord("Q"):
            app.PostMessage(self.getMainWnd(), app.WM_CLOSE, 0, 0)
        return D3DApp.msgProc(self, msg, wParam, lParam)


demo = InputDemo()
app.gd3dApp = demo
app.gDInput = DirectInput(DISCL_NONEXCLUSIVE | DISCL_FOREGROUND, DISCL_NONEXCLUSIVE | DISCL_FOREGROUND)
code = demo.run()
print("exit %d" % code, flush=True)
