<?xml version="1.0" encoding="UTF-8"?>
<calibration>
  <projection>frame</projection>
  <width>1000</width>
  <height>750</height>
  <f>1250.0</f>
  <cx>6.5</cx>
  <cy>-4.25</cy>
  <b1>0.4</b1>
  <k1>-0.1</k1>
  <k2>0.04</k2>
  <k3>-0.008</k3>
  <p1>0.0004</p1>
  <p2>-0.0003</p2>
  <date>2024-05-01T12:00:00Z</date>
</calibration>
