"""A notebook in plain Python: simulate the Khepera, estimate where its sensors
are, draw the layout and compare it with the truth. Run it with Debian's
interpreter and the module on the path:

    PYTHONPATH=build/python /usr/bin/python3 examples/notebook.py
"""
import bodyschema

# 1. a recording: the Khepera rotating in place, 5,000 steps of 64 ms
readings, names, truth = bodyschema.simulate("khepera-rotate", steps=5000, seed=1)
print(f"{readings.shape[0]} samples of {len(names)} sensors")

# 2. the body schema, with Table 1's Khepera parameters
positions = bodyschema.estimate(readings, names, preset="khepera")

# 3. against the truth, reduced to the estimate's 2 dimensions
truth_2d = bodyschema.truth_for_estimate(truth, 2)
print(f"Procrustes error {bodyschema.procrustes_error(truth_2d, positions):.3f}, "
      f"e_r (eq. 8) {bodyschema.relative_error(truth_2d, positions):.3f}")

# 4. a picture: the estimate aligned onto the truth
bodyschema.plot(positions, "khepera_layout.png", names, truth=truth_2d)
print("layout drawn in khepera_layout.png")
