"""Stacks PNG figures top to bottom into one small PNG for the docs.

    python3 docs/figures/stack.py OUT.png IN1.png IN2.png ...

The result is scaled to 70 % and reduced to 96 colours (Pillow: `pip install pillow`).
Used for the Taylor-bar figures of docs/validation.md, from the `pressure_<t>us.png`
and `interface_<t>us.png` that `examples/taylor_bar.rs` writes.
"""
import sys

from PIL import Image

out, files = sys.argv[1], sys.argv[2:]
images = [Image.open(f).convert("RGB") for f in files]
width = max(i.width for i in images)
stack = Image.new("RGB", (width, sum(i.height for i in images)), "white")
y = 0
for image in images:
    stack.paste(image, (0, y))
    y += image.height
stack = stack.resize((int(stack.width * 0.7), int(stack.height * 0.7)), Image.LANCZOS)
stack.quantize(colors=96, method=Image.MEDIANCUT).save(out, optimize=True)
