# Procedural trolley families for dataset rendering (sim/twin/trolley_build.py). Each build draws every
# range uniformly and every choice from its list; *_scale multiplies config/trolley.yaml's
# dimension (length, width, handle height). The 6 keypoints are computed from each build.
# `held_out` is never rendered into train/val/test: it is the dataset's `unseen_family` split.
held_out: front_basket_loop
families:
  - name: classic_rear_basket
    description: the common airport build; solid basket over the rear, flat rear board, upright handle
    basket: rear
    basket_styles: [solid]
    panel_probability: 1.0
    panel_shapes: [rect, rounded]
    panel_height_scale: [0.8, 1.1]
    handles: [straight]
    deck_styles: [plate]
    finishes: [chrome, painted, black]
    brake_bar_probability: 0.3
    length_scale: [0.93, 1.07]
    width_scale: [0.93, 1.07]
    height_scale: [0.94, 1.06]
  - name: wire_rear_basket
    description: wire-mesh basket over the rear, slatted deck, brake bar on most
    basket: rear
    basket_styles: [mesh]
    panel_probability: 0.7
    panel_shapes: [rect, split]
    panel_height_scale: [0.6, 1.0]
    handles: [straight, swept]
    handle_setback_m: [0.03, 0.09]
    deck_styles: [slats, plate]
    finishes: [chrome, black]
    brake_bar_probability: 0.7
    length_scale: [0.9, 1.1]
    width_scale: [0.9, 1.05]
    height_scale: [0.92, 1.08]
  - name: open_frame
    description: no basket and often no board; a bare frame with a swept handle
    basket: none
    panel_probability: 0.35
    panel_shapes: [rect]
    panel_height_scale: [0.5, 0.8]
    handles: [swept, straight]
    handle_setback_m: [0.04, 0.11]
    deck_styles: [plate, slats]
    finishes: [chrome, painted]
    brake_bar_probability: 0.5
    tube_radius_m: [0.010, 0.014]
    length_scale: [0.9, 1.08]
    width_scale: [0.9, 1.08]
    height_scale: [0.9, 1.05]
  - name: billboard
    description: tall advertising board at the rear and boards on both sides, painted frame
    basket: rear
    basket_styles: [solid, mesh]
    panel_probability: 1.0
    panel_shapes: [rect, rounded]
    panel_height_scale: [1.1, 1.45]
    handles: [straight, loop]
    deck_styles: [plate]
    finishes: [painted, black]
    brake_bar_probability: 0.4
    side_board_probability: 0.8
    length_scale: [0.95, 1.1]
    width_scale: [0.95, 1.1]
    height_scale: [0.95, 1.1]
  - name: heavy_duty
    description: large casters with long trail, thick tubes, high deck, wire basket
    basket: rear
    basket_styles: [mesh, solid]
    panel_probability: 0.6
    panel_shapes: [split, rect]
    panel_height_scale: [0.6, 0.9]
    handles: [loop, straight]
    deck_styles: [slats]
    finishes: [black, chrome, painted]
    brake_bar_probability: 0.6
    deck_height_m: [0.22, 0.27]
    tube_radius_m: [0.017, 0.022]
    wheel_radius_m: [0.07, 0.09]
    caster_trail_m: [0.035, 0.05]
    caster_inset_m: [0.06, 0.09]
    length_scale: [0.98, 1.12]
    width_scale: [1.0, 1.12]
    height_scale: [0.95, 1.08]
  - name: compact_front_basket
    description: short and narrow, small wheels, low deck, solid basket over the front half
    basket: front
    basket_styles: [solid]
    panel_probability: 0.5
    panel_shapes: [rect, rounded]
    panel_height_scale: [0.5, 0.9]
    handles: [straight, swept]
    handle_setback_m: [0.02, 0.06]
    deck_styles: [plate]
    finishes: [painted, chrome]
    length_scale: [0.88, 0.96]
    width_scale: [0.88, 0.97]
    height_scale: [0.88, 0.97]
    deck_height_m: [0.14, 0.19]
    wheel_radius_m: [0.045, 0.06]
    caster_trail_m: [0.02, 0.03]
  - name: front_basket_loop
    description: held out; wire basket over the front, loop handle, split or no rear board
    basket: front
    basket_styles: [mesh]
    panel_probability: 0.6
    panel_shapes: [split, rounded]
    panel_height_scale: [0.7, 1.2]
    handles: [loop]
    deck_styles: [slats, plate]
    finishes: [chrome, painted, black]
    brake_bar_probability: 0.5
    side_board_probability: 0.3
    length_scale: [0.92, 1.08]
    width_scale: [0.92, 1.08]
    height_scale: [0.92, 1.08]
    wheel_radius_m: [0.06, 0.08]
