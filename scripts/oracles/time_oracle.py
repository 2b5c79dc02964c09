"""Known answers for CF time decoding, from cftime (the library netCDF4-python uses).

Each case: units, calendar, value, the calendar date cftime gives (ISO, in the file's
calendar), and the Unix seconds the importer must produce. Real calendars (standard,
proleptic_gregorian, julian) name instants, so that is cftime's own count from the Unix
epoch (Julian 1969-12-19 is Gregorian 1970-01-01). Model calendars do not, so it is the
date read as a real UTC date-time; null where the real calendar lacks the date, such as
30 February in a 360_day calendar.
"""
import datetime
import json

import cftime

CASES = [
    ("days since 2000-12-31 00:00:00", "standard", [8702.0, 8702.125, 8710.0]),
    ("hours since 2023-02-25 12:00:00", "proleptic_gregorian", [120.0, 144.5, 168.0]),
    ("days since 1900-1-1", "standard", [0.0, 37255.0, 37255.75]),
    ("seconds since 1970-01-01T00:00:00Z", "standard", [1439128508.19791, -86400.0]),
    ("seconds since 1970-01-01 00:00:00 UTC", "gregorian", [1388569361.70819]),
    ("milliseconds since 1970-01-01", "standard", [1.0e12]),
    ("minutes since 2014-07-02 23:35:00", "standard", [0.0, 90.0, 1440.0]),
    ("hours since 2016-02-01 00:00:00 -06:00", "standard", [0.0, 6.0]),
    ("days since 1950-01-01", "noleap", [0.0, 59.0, 18350.5, 36500.0]),
    ("days since 1950-01-01", "365_day", [365.0]),
    ("days since 2000-01-01", "360_day", [0.0, 29.0, 58.0, 59.0, 359.75, 3600.0]),
    ("days since 2000-01-01", "all_leap", [59.0, 425.0, 366.0]),
    ("days since 1582-10-01", "standard", [0.0, 3.0, 4.0, 10.0]),
    ("days since 0001-01-01 00:00:00", "standard", [730119.0, 577737.0]),
    ("days since 2000-01-01", "julian", [0.0, 100.0]),
    ("days since 1500-03-01", "proleptic_gregorian", [0.0, 36500.0]),
    ("hours since 1-1-1 00:00:00", "proleptic_gregorian", [17531184.0]),
]

out = []
for units, calendar, values in CASES:
    for v in values:
        d = cftime.num2date(v, units, calendar=calendar, only_use_cftime_datetimes=True)
        iso = "%04d-%02d-%02dT%02d:%02d:%02d.%06d" % (d.year, d.month, d.day, d.hour, d.minute, d.second, d.microsecond)
        if calendar in ("standard", "gregorian", "proleptic_gregorian"):
            unix = float(cftime.date2num(d, "seconds since 1970-01-01", calendar=calendar))
        elif calendar == "julian":
            unix = float(cftime.date2num(d, "seconds since 1969-12-19", calendar="julian"))
        else:
            try:
                real = datetime.datetime(d.year, d.month, d.day, d.hour, d.minute, d.second, d.microsecond,
                                         tzinfo=datetime.timezone.utc)
                unix = real.timestamp()
            except ValueError:
                unix = None
        out.append({"units": units, "calendar": calendar, "value": v, "date": iso, "unix": unix})
print(json.dumps({"cftime": cftime.__version__, "cases": out}, indent=1))
