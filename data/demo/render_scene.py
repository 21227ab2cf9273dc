"""Render data/demo/scene.png: the demo scene drawn with Pillow, every object labelled.

Run from the repository root: `python data/demo/render_scene.py` (deterministic output).
"""

from __future__ import annotations

from pathlib import Path

from PIL import Image, ImageDraw, ImageFont

WIDTH, HEIGHT = 640, 420


def _label(draw: ImageDraw.ImageDraw, xy: tuple[int, int], text: str) -> None:
    font = ImageFont.load_default()
    x, y = xy
    box = draw.textbbox((x, y), text, font=font)
    draw.rectangle((box[0] - 3, box[1] - 2, box[2] + 3, box[3] + 2), fill="white", outline="black")
    draw.text((x, y), text, fill="black", font=font)


def render() -> Image.Image:
    """The scene: table, rack with the orange bowl, pot with lid and corn, closed yellow drawer."""
    img = Image.new("RGB", (WIDTH, HEIGHT), (222, 230, 240))
    d = ImageDraw.Draw(img)
    # table top, with stains (the table is dirty)
    d.rectangle((20, 250, 620, 290), fill=(150, 105, 60), outline="black")
    for x in (120, 300, 470):
        d.ellipse((x, 258, x + 30, 270), fill=(95, 70, 40))
    _label(d, (30, 296), "table (dirty)")
    # drawer cabinet under the table: the yellow drawer, closed, the towel inside (shown dashed)
    d.rectangle((400, 292, 600, 400), fill=(230, 200, 40), outline="black", width=2)
    d.rectangle((480, 330, 520, 340), fill=(90, 90, 90))
    for x in range(420, 580, 12):
        d.line((x, 375, x + 6, 375), fill=(60, 60, 200), width=2)
    _label(d, (410, 380), "yellow drawer (closed), towel inside")
    # rack with the orange bowl on it
    d.rectangle((60, 170, 200, 180), fill=(120, 120, 120), outline="black")
    d.line((70, 180, 70, 250), fill=(120, 120, 120), width=5)
    d.line((190, 180, 190, 250), fill=(120, 120, 120), width=5)
    d.chord((85, 120, 175, 200), 0, 180, fill=(245, 140, 30), outline="black")
    _label(d, (70, 95), "orange bowl on rack")
    # pot with a lid, the corn inside
    d.rectangle((300, 180, 400, 250), fill=(70, 70, 80), outline="black")
    d.rectangle((290, 168, 410, 180), fill=(180, 180, 190), outline="black")
    d.rectangle((340, 158, 360, 168), fill=(180, 180, 190), outline="black")
    d.ellipse((330, 195, 372, 240), fill=(250, 220, 60), outline="black")
    _label(d, (290, 135), "pot with lid")
    _label(d, (322, 212), "corn")
    # the robot gripper, open and empty
    d.line((520, 20, 520, 90), fill="black", width=4)
    d.line((505, 90, 535, 90), fill="black", width=4)
    d.line((505, 90, 505, 115), fill="black", width=4)
    d.line((535, 90, 535, 115), fill="black", width=4)
    _label(d, (470, 122), "robot hand (free)")
    return img


if __name__ == "__main__":
    out = Path(__file__).resolve().parent / "scene.png"
    render().save(out, format="PNG", optimize=False)
    print(out)
