"""Reads the temporal XDMF files floe's modules write (DIR/<name>.xdmf beside <name>_fields.h5):
shared by the plot tools. Standard library only."""
import os
import sys
import xml.etree.ElementTree as ET


def grids(xdmf_path):
    """[(time, {'geometry': path, 'topology': path or None, attribute name: path})], one per
    output step in file order; paths are the datasets inside the HDF5 file."""
    if not os.path.exists(xdmf_path):
        sys.exit(f"{xdmf_path}: not found (did the run write field outputs? output.fields)")
    root = ET.parse(xdmf_path).getroot()

    def ref(elem):
        text = elem.find("DataItem").text.strip()
        return text.split(":", 1)[1] if ":" in text else text
    out = []
    for g in root.iter("Grid"):
        if g.find("Geometry") is None:
            continue
        d = {"geometry": ref(g.find("Geometry"))}
        topo = g.find("Topology")
        d["topology"] = ref(topo) if topo is not None and topo.find("DataItem") is not None else None
        for a in g.findall("Attribute"):
            d[a.get("Name")] = ref(a)
        t = g.find("Time")
        out.append((float(t.get("Value")) if t is not None else 0.0, d))
    if not out:
        sys.exit(f"{xdmf_path}: no grid with geometry")
    return out
