# A buzzer pattern, as the fall detector raises it (the manual's buzzer message).
std_msgs/Header header
bool active          # true while the alarm sounds; false: stop sounding
float64 frequency_hz # tone frequency
float64 on_time_s    # tone on per beep
float64 off_time_s   # silence between beeps
uint32 repeat        # beeps to sound; 0 repeats until an inactive Alarm arrives
